// The kiosk's multiparty behaviour on the real script, engine, realizer and motion engine (thesis 5.3,
// 5.5): when a line counts as said, interrupted stops, the script's timers, turn-taking, gaze and
// locomotion, each read from what the stages publish on the bus.
#include <gtest/gtest.h>

#include <algorithm>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/pose.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "dubravka/dialogue/bus_adapter.hpp"
#include "dubravka/kiosk/gaze_share.hpp"
#include "dubravka/kiosk/kiosk.hpp"

namespace dubravka::kiosk {
namespace {

const std::filesystem::path kTests = DUBRAVKA_TEST_DATA;

Users visitors(bool left, bool right) {
  Users u;
  u.count = (left ? 1 : 0) + (right ? 1 : 0);
  u.users = {{"left", left, left ? "agent" : "", left ? 1 : -1}, {"right", right, right ? "agent" : "", right ? 2 : -1}};
  return u;
}

double seconds(TimePoint t) { return to_seconds(t - TimePoint{}); }

class ConversationTest : public ::testing::Test {
 protected:
  ConversationTest() : clock_(TimePoint{}) {
    SubscribeOptions now;
    now.delivery = Delivery::Inline;
    for (const char* type : {"realizer.feedback", "realizer.pose", "dialogue.utterance", "output.bml"})
      subs_.push_back(bus_.subscribe(type, [this](const Message& m) { seen_.push_back(m); }, now));
    KioskOptions options;
    options.script = kTests / "../scripts/dubrovnik.aiml";
    options.timing = "estimated";  // lengths that do not depend on the espeak-ng voice
    options.keep_audio = true;     // her voice as heard (Kiosk::agent_audio)
    kiosk_ = std::make_unique<Kiosk>(bus_, clock_, options);
  }
  ~ConversationTest() override {
    kiosk_.reset();
    for (auto& s : subs_) s.unsubscribe();
  }

  template <class T>
  void send(T value, std::optional<double> origin = std::nullopt) {
    TimePoint at = origin ? TimePoint{} + from_seconds(*origin) : clock_.now();
    bus_.publish(make_message(std::move(value), "test", at, clock_));
  }
  void say(const std::string& area, const std::string& text, double duration) {
    SpeechRecognized r;
    r.area = area;
    r.text = text;
    r.duration = duration;
    send(r, now() - duration);  // the origin of a recognition is the start of the speech
  }
  void activity(const std::string& area, bool speaking) {
    SpeechActivity a;
    a.area = area;
    a.microphone = area;
    a.speaking = speaking;
    send(a);
  }
  // What the ASR says of speech that gets no answer (a cough, a hum): the visitor's turn is over.
  void ignored(const std::string& area) {
    SpeechIgnored i;
    i.area = area;
    i.reason = "non-speech";
    send(i);
  }
  void run_until(double s) {
    while (now() < s - 1e-9) {
      clock_.advance(from_seconds(0.1));
      kiosk_->tick();
    }
  }
  // Runs until the realizer has nothing left to do (at most `limit` seconds of session time).
  void run_until_quiet(double limit) {
    run_until(now() + 0.1);
    while (!kiosk_->realizer_idle() && now() < limit) run_until(now() + 0.1);
  }
  double now() const { return seconds(clock_.now()); }
  std::optional<SpokenLine> line(const std::string& part) const {
    for (const auto& l : kiosk_->spoken())
      if (l.utterance.text.find(part) != std::string::npos) return l;
    return std::nullopt;
  }
  int lines_with(const std::string& part) const {
    int n = 0;
    for (const auto& l : kiosk_->spoken()) n += l.utterance.text.find(part) != std::string::npos;
    return n;
  }
  // When the realizer reported `id` of `block` (the first time), from the feedback's origin.
  std::optional<double> reported(const std::string& block, const std::string& id) const {
    for (const Message& m : seen_)
      if (const auto* f = m.get<RealizerFeedback>(); f && f->block == block && f->id == block + ":" + id) return seconds(m.origin);
    return std::nullopt;
  }

  LocalBus bus_;
  VirtualClock clock_;
  std::vector<Subscription> subs_;
  std::vector<Message> seen_;
  std::unique_ptr<Kiosk> kiosk_;
};

// Fault 1: an answer was stamped with the start of the question that caused it, and a line counted as
// said as soon as it was decided.
TEST_F(ConversationTest, ALineIsSaidWhenItsFirstSamplePlaysNotWhenTheQuestionBegan) {
  send(visitors(true, false));
  run_until_quiet(30);
  const double asked_until = now();
  say("left", "yes", 1.5);
  EXPECT_FALSE(line("in for a treat")) << "counted as said before any of it played";
  run_until(now() + 1);
  auto answer = line("in for a treat");
  ASSERT_TRUE(answer);
  EXPECT_GE(seconds(answer->time), asked_until - 1e-6) << "stamped before the visitor had finished asking";
  const auto start = reported(answer->utterance.bml_id, "speech1:start");
  ASSERT_TRUE(start);
  EXPECT_DOUBLE_EQ(seconds(answer->time), *start);
  const auto lines = kiosk_->spoken();
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_LE(lines[i - 1].time, lines[i].time);
}

// Fault 2: the realizer resumed the paused stop and the script told it again ("As I was saying").
TEST_F(ConversationTest, AnInterruptedTourStopIsResumedOnceFromTheSentenceThatWasCutOff) {
  send(visitors(true, false));
  run_until_quiet(30);
  say("left", "yes", 1.0);
  // "in for a treat"; the Pile Gate stop follows at its end.
  while (!line("We are standing at the Pile Gate") && now() < 90) run_until(now() + 0.1);
  auto stop = line("We are standing at the Pile Gate");
  ASSERT_TRUE(stop);
  const std::string block = stop->utterance.bml_id;
  // Into the second sentence ("Around us run ..."), then a question.
  while (!reported(block, "speech1:w14") && now() < 120) run_until(now() + 0.1);
  ASSERT_TRUE(reported(block, "speech1:w14")) << "no mark at the second sentence";
  run_until(now() + 1.0);
  const double asked = now();
  say("left", "how long are the walls", 1.2);
  run_until(now() + 60);
  for (const Message& m : seen_) {
    const auto* f = m.get<RealizerFeedback>();
    if (f && f->block == block && f->kind == "syncPointProgress") {
      EXPECT_LE(seconds(m.origin), asked + 1e-6) << "the interrupted block went on: " << f->id;
    }
  }
  EXPECT_EQ(lines_with("saying"), 1);
  auto resumed = line("saying");
  ASSERT_TRUE(resumed);
  EXPECT_EQ(resumed->utterance.text.find("We are standing"), std::string::npos) << resumed->utterance.text;
  EXPECT_NE(resumed->utterance.text.find("saying: Around us run the city walls"), std::string::npos) << resumed->utterance.text;
  EXPECT_EQ(lines_with("1464"), 2) << "the stop's last sentence: cut off once, said once";
  // The next stop follows the resumption at once.
  auto next = line("In front of us is Stradun");
  ASSERT_TRUE(next);
  auto resumed_end = reported(resumed->utterance.bml_id, "end");
  ASSERT_TRUE(resumed_end);
  EXPECT_LE(seconds(next->time) - *resumed_end, 0.5);
}

// Fault 3: the 20 s answer timer ran from when the welcome was decided, not from the end of its question.
TEST_F(ConversationTest, TheAnswerTimerRunsFromTheEndOfTheQuestion) {
  send(visitors(true, false));
  run_until(60);
  auto welcome = line("Is this your first time");
  auto never = line("Never mind");
  ASSERT_TRUE(welcome && never);
  auto asked = reported(welcome->utterance.bml_id, "end");
  ASSERT_TRUE(asked);
  EXPECT_GE(seconds(never->time) - *asked, 19.9);
  EXPECT_LE(seconds(never->time) - *asked, 20.5);
}

TEST_F(ConversationTest, AVisitorSpeakingHoldsTheTimersAndSheDoesNotTalkOverThem) {
  send(visitors(true, false));
  run_until_quiet(30);
  const double asked = now();
  run_until(asked + 15);
  activity("left", true);
  run_until(asked + 25);
  for (const auto& l : kiosk_->spoken()) EXPECT_LT(seconds(l.time), asked + 15) << l.utterance.text;
  activity("left", false);
  ignored("left");
  run_until(asked + 40);
  auto never = line("Never mind");
  ASSERT_TRUE(never);
  EXPECT_GE(seconds(never->time), asked + 29.5) << "the visitor's 10 s of speech did not hold the timer";
}

TEST_F(ConversationTest, SheWaitsForTheEndOfAVisitorsSpeechBeforeTheNextLine) {
  send(visitors(true, false));
  run_until_quiet(30);
  say("left", "yes", 1.0);
  run_until(now() + 0.5);
  activity("right", true);  // someone speaks while she finishes "in for a treat"
  run_until_quiet(now() + 30);
  run_until(now() + 3);
  const double quiet = now();
  EXPECT_FALSE(line("Pile Gate")) << "the tour went on over the visitor";
  activity("right", false);
  run_until(now() + 1);
  EXPECT_FALSE(line("Pile Gate")) << "the visitor's speech has not been recognized yet";
  ignored("right");
  run_until(now() + 1);
  auto stop = line("Pile Gate");
  ASSERT_TRUE(stop);
  EXPECT_GE(seconds(stop->time), quiet);
}

TEST_F(ConversationTest, NoLineWithoutWordsAndSheWalksTowardTheVisitorAndBack) {
  send(visitors(true, false));
  run_until_quiet(30);
  say("left", "bye", 0.6);
  run_until_quiet(now() + 20);
  send(visitors(false, false));
  run_until(now() + 12);
  for (const auto& l : kiosk_->spoken()) EXPECT_FALSE(l.utterance.text.empty()) << "an empty line to " << l.utterance.addressee;
  float furthest = 0, last = 1;
  for (const Message& m : seen_)
    if (const auto* p = m.get<CharacterPose>()) {
      furthest = std::max(furthest, p->root_position.x);
      last = std::hypot(p->root_position.x, p->root_position.z);
    }
  EXPECT_GT(furthest, 0.2f) << "she did not walk toward the visitor on her left";
  EXPECT_LT(last, 0.05f) << "she is not back at her place";
}

TEST_F(ConversationTest, HerGazeIsOnTheAddresseeWhileSheSpeaksToOne) {
  send(visitors(true, false));
  run_until_quiet(30);
  say("left", "yes", 1.0);
  run_until(now() + 60);  // "in for a treat" and the first stops of the tour
  const SpeakingGaze g = speaking_gaze(seen_);
  EXPECT_GE(g.utterances, 3);
  EXPECT_GE(g.share(), 0.7) << g.on_addressee_s << " of " << g.speaking_s << " s";
  RecordProperty("gaze_share", std::to_string(g.share()));
  RecordProperty("speaking_s", std::to_string(g.speaking_s));
}

TEST_F(ConversationTest, WhileSilentSheLooksAtAVisitorWhoSpeaks) {
  send(visitors(true, true));
  run_until_quiet(90);
  const double t = now();
  // The visitor she is not looking at speaks.
  std::string looked_at;
  for (const Message& m : seen_)
    if (const auto* p = m.get<CharacterPose>()) looked_at = gazed_user(*p);
  const std::string speaker = looked_at == "right" ? "left" : "right";
  EXPECT_LT(gaze_share(seen_, TimePoint{} + from_seconds(t - 1), TimePoint{} + from_seconds(t), speaker), 0.5);
  activity(speaker, true);
  run_until(t + 3);
  EXPECT_GE(gaze_share(seen_, TimePoint{} + from_seconds(t + 1), TimePoint{} + from_seconds(t + 3), speaker), 0.8);
}

// Barge-in (thesis 5.5 step 3, "the agent stops and listens"): she talked on over a visitor until his
// recognition result came. The stop's second sentence begins; 0.2 s later the visitor starts a long
// question (8 s; her next sentence would begin about 5 s into it).
class BargeInTest : public ConversationTest {
 protected:
  // Returns the stop's block; `cut_in` is when the visitor began.
  std::string cut_into_the_pile_gate_stop(double& cut_in) {
    send(visitors(true, false));
    run_until_quiet(30);
    say("left", "yes", 1.0);
    while (!line("We are standing at the Pile Gate") && now() < 90) run_until(now() + 0.1);
    auto stop = line("We are standing at the Pile Gate");
    if (!stop) return "";
    const std::string block = stop->utterance.bml_id;
    while (!reported(block, "speech1:w14") && now() < 120) run_until(now() + 0.1);
    run_until(now() + 0.2);
    cut_in = now();
    activity("left", true);
    return block;
  }
  // The block's sync points reported with an origin in [from, to].
  std::vector<std::string> reported_between(const std::string& block, double from, double to) const {
    std::vector<std::string> out;
    for (const Message& m : seen_)
      if (const auto* f = m.get<RealizerFeedback>();
          f && f->block == block && f->kind == "syncPointProgress" && seconds(m.origin) >= from && seconds(m.origin) <= to)
        out.push_back(f->id + "@" + std::to_string(seconds(m.origin)));
    return out;
  }
  int pauses_sent() const {
    int n = 0;
    for (const Message& m : seen_)
      if (const auto* b = m.get<BmlRequest>(); b && b->priority == BmlPriority::Interrupt) ++n;
    return n;
  }
};

TEST_F(BargeInTest, SheStopsOnceTheVisitorHasSpokenOverHerAWhileAndGoesOnWhenNothingIsToBeAnswered) {
  double cut_in = 0;
  const std::string block = cut_into_the_pile_gate_stop(cut_in);
  ASSERT_FALSE(block.empty());
  run_until(cut_in + 8);
  activity("left", false);
  run_until(now() + 0.5);
  const double result = now();
  ignored("left");
  EXPECT_EQ(pauses_sent(), 1);
  const double grace = dialogue::BusAdapterOptions::kBargeInGrace.count() / 1e9;
  const auto during = reported_between(block, cut_in + grace + 0.15, result);
  EXPECT_TRUE(during.empty()) << "she talked on over the visitor: " << during.front();
  // Nothing to answer: the same line goes on where it stopped (no "As I was saying"), and ends.
  run_until(now() + 30);
  // Its next sentence was about 4 s away when she paused.
  EXPECT_FALSE(reported_between(block, result, result + 6).empty()) << "her line did not go on at once";
  EXPECT_TRUE(reported(block, "end"));
  EXPECT_EQ(lines_with("saying"), 0);
  EXPECT_EQ(lines_with("We are standing at the Pile Gate"), 1);
}

TEST_F(BargeInTest, HerPausedLineIsReplacedByTheAnswerAndResumedOnceAfterIt) {
  double cut_in = 0;
  const std::string block = cut_into_the_pile_gate_stop(cut_in);
  ASSERT_FALSE(block.empty());
  run_until(cut_in + 3);
  activity("left", false);
  run_until(now() + 0.5);
  say("left", "how long are the walls", 3.0);
  const double result = now();
  run_until(now() + 60);
  EXPECT_EQ(pauses_sent(), 1);
  const double grace = dialogue::BusAdapterOptions::kBargeInGrace.count() / 1e9;
  EXPECT_TRUE(reported_between(block, cut_in + grace + 0.15, now()).empty());
  auto answer = line("nine hundred and forty");
  ASSERT_TRUE(answer);
  EXPECT_GE(seconds(answer->time), result - 1e-6);
  EXPECT_EQ(lines_with("saying"), 1);
  auto resumed = line("saying");
  ASSERT_TRUE(resumed);
  EXPECT_NE(resumed->utterance.text.find("saying: Around us run the city walls"), std::string::npos) << resumed->utterance.text;
}

// Her voice went on under the visitor while the realizer held her line (its sync points, gestures
// and end): now it falls silent at the pause and the line's rest follows the visitor's result.
TEST_F(BargeInTest, HerVoiceIsSilentWhileSheListensAndGoesOnAfterIt) {
  double cut_in = 0;
  const std::string block = cut_into_the_pile_gate_stop(cut_in);
  ASSERT_FALSE(block.empty());
  run_until(cut_in + 6);
  activity("left", false);
  run_until(now() + 0.5);
  const double result = now();
  ignored("left");
  run_until(now() + 30);
  std::optional<double> paused;
  for (const Message& m : seen_)
    if (const auto* b = m.get<BmlRequest>(); b && b->priority == BmlPriority::Interrupt) paused = seconds(m.origin);
  ASSERT_TRUE(paused);
  int rate = 0;
  const std::vector<std::int16_t> voice = kiosk_->agent_audio(&rate);
  ASSERT_GT(rate, 0);
  auto energy = [&](double from, double to) {
    double e = 0;
    for (auto i = static_cast<std::size_t>(from * rate); i < voice.size() && i < to * rate; ++i) e += double(voice[i]) * voice[i];
    return e;
  };
  EXPECT_GT(energy(cut_in, *paused), 0.0);
  EXPECT_EQ(energy(*paused + 0.01, result), 0.0) << "her voice plays on under the visitor she listens to";
  EXPECT_GT(energy(result + 0.2, result + 2), 0.0) << "the rest of her line did not follow";
}

// Both visitors speak over her (a collision): she paused for the first; his result comes while the
// other still speaks. Her answer and the end of the pause wait for the other (she went on over him).
TEST_F(BargeInTest, InACollisionSheWaitsForTheOtherVisitorBeforeSheSpeaksAgain) {
  double cut_in = 0;
  const std::string block = cut_into_the_pile_gate_stop(cut_in);
  ASSERT_FALSE(block.empty());
  run_until(now() + 0.2);
  activity("right", true);
  run_until(cut_in + 3);
  ASSERT_EQ(pauses_sent(), 1);
  activity("left", false);
  run_until(now() + 0.5);
  const std::size_t before = seen_.size();
  ignored("left");
  run_until(now() + 1.5);
  for (std::size_t i = before; i < seen_.size(); ++i) {
    if (const auto* b = seen_[i].get<BmlRequest>()) ADD_FAILURE() << "while the right visitor speaks: " << b->xml;
    if (const auto* f = seen_[i].get<RealizerFeedback>(); f && f->block == block && f->kind == "syncPointProgress")
      ADD_FAILURE() << "her line went on over the right visitor: " << f->id;
  }
  activity("right", false);
  run_until(now() + 0.5);
  const double result = now();
  ignored("right");
  run_until(now() + 10);
  EXPECT_FALSE(reported_between(block, result, result + 6).empty()) << "her line did not go on after both had finished";
}

// A 0.6 s cough: the endpointer says its voice has ended 0.5 s after it (as for every sound).
TEST_F(BargeInTest, ACoughDoesNotStopHer) {
  double cut_in = 0;
  const std::string block = cut_into_the_pile_gate_stop(cut_in);
  ASSERT_FALSE(block.empty());
  run_until(cut_in + 1.1);
  activity("left", false);
  ignored("left");
  run_until(now() + 10);
  EXPECT_EQ(pauses_sent(), 0);
}

TEST(GazeShare, ADirectionIsOnTheUserItPointsAt) {
  const Vec3 eye{0, 1.6f, 0};
  EXPECT_EQ(gazed_user(29.4, 1.4, eye), "left");
  EXPECT_EQ(gazed_user(-29.4, 1.4, eye), "right");
  EXPECT_EQ(gazed_user(0, 0, eye), "");
  EXPECT_EQ(gazed_user(29.4, -40, eye), "");
  // From a step toward the left visitor, she looks less far to the side to see them.
  EXPECT_EQ(gazed_user(25.6, 1.4, Vec3{0.35f, 1.6f, 0.45f}), "left");
  EXPECT_EQ(gazed_user(45, 1.4, Vec3{0.35f, 1.6f, 0.45f}), "");
  CharacterPose none;
  EXPECT_EQ(gazed_user(none), "");
}

}  // namespace
}  // namespace dubravka::kiosk
