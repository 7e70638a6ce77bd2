// The kiosk's stages after the inputs, with the real script, engine and realizer on one bus: what
// perception and ASR would publish goes in, the tour comes out and advances as utterances end.
#include <gtest/gtest.h>

#include "dubravka/kiosk/kiosk.hpp"
#include "dubravka/core/diagnostic.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/speech_messages.hpp"

namespace dubravka::kiosk {
namespace {

const std::filesystem::path kTests = DUBRAVKA_TEST_DATA;

Users one_visitor_left() {
  Users u;
  u.count = 1;
  u.event = "arrival";
  u.area = "left";
  u.users = {{"left", true, "agent", 1}, {"right", false, "", -1}};
  return u;
}

class KioskTest : public ::testing::Test {
 protected:
  KioskTest() : clock_(TimePoint{}) {
    KioskOptions options;
    options.script = kTests / "../scripts/dubrovnik.aiml";
    // The realizer core's syllable estimate: utterance lengths (and so where a stop is interrupted)
    // do not depend on the espeak-ng voice. The replay tests run the kiosk with real speech.
    options.timing = "estimated";
    kiosk_ = std::make_unique<Kiosk>(bus_, clock_, options);
  }
  ~KioskTest() override { kiosk_.reset(); }

  template <class T>
  void send(T value) {
    bus_.publish(make_message(std::move(value), "test", clock_.now(), clock_));
  }
  // Ticks every 100 ms, as a 10 fps camera would.
  void run_until(double seconds) {
    while (to_seconds(clock_.now() - TimePoint{}) < seconds) {
      clock_.advance(from_seconds(0.1));
      kiosk_->tick();
    }
  }
  bool said(const std::string& part) const {
    for (const auto& line : kiosk_->spoken())
      if (line.utterance.text.find(part) != std::string::npos) return true;
    return false;
  }

  LocalBus bus_;
  VirtualClock clock_;
  std::unique_ptr<Kiosk> kiosk_;
};

TEST_F(KioskTest, AVisitorIsWelcomedAndTheTourRunsOnAsEachUtteranceEnds) {
  run_until(2);
  send(one_visitor_left());
  run_until(3);
  ASSERT_TRUE(said("welcome to Dubrovnik"));
  EXPECT_EQ(kiosk_->dialogue_state(), "FirstTime");
  // No answer within 20 s: the tour starts anyway, and each stop follows when the realizer reports the
  // previous block's end (nobody sends "finished" by hand here).
  run_until(140);
  EXPECT_TRUE(said("Pile Gate"));
  const auto lines = kiosk_->spoken();
  ASSERT_GE(lines.size(), 4u) << "the tour did not advance on the realizer's block ends";
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_LE(lines[i - 1].time, lines[i].time);
}

TEST_F(KioskTest, AnAnswerFromTheVisitorIsRespondedTo) {
  send(one_visitor_left());
  run_until(12);  // the welcome is long; answer after it
  SpeechRecognized yes;
  yes.area = "left";
  yes.text = "yes";
  send(yes);
  run_until(13);
  const auto lines = kiosk_->spoken();
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines[1].utterance.addressee, "left");
  EXPECT_NE(lines[1].utterance.text.find("in for a treat"), std::string::npos) << lines[1].utterance.text;
}

TEST(Kiosk, RefusesToStartWithABadScriptAndNamesTheProblem) {
  LocalBus bus;
  VirtualClock clock(TimePoint{});
  KioskOptions options;
  options.script = kTests / "dialogue/data/bad/unclosed_tag.aiml";
  try {
    Kiosk kiosk(bus, clock, options);
    FAIL() << "a broken script was accepted";
  } catch (const InputError& e) {
    ASSERT_FALSE(e.diagnostics().empty());
    EXPECT_EQ(e.diagnostics()[0].file.filename(), "unclosed_tag.aiml");
    EXPECT_GT(e.diagnostics()[0].line, 0);
  }
  options.script = kTests / "no/such/script.aiml";
  EXPECT_THROW(Kiosk(bus, clock, options), InputError);
}

}  // namespace
}  // namespace dubravka::kiosk

namespace dubravka::kiosk {
namespace {

TEST_F(KioskTest, AnInterruptedTourStopResumesFromTheSentenceThatWasCutOff) {
  send(one_visitor_left());
  run_until(45);  // the welcome, the answer timer, and well into the Pile Gate stop
  ASSERT_TRUE(said("Pile Gate"));
  Users both = one_visitor_left();
  both.count = 2;
  both.event = "arrival";
  both.area = "right";
  both.users[1] = {"right", true, "agent", 2};
  send(both);
  run_until(120);
  std::string resumed;
  for (const auto& line : kiosk_->spoken())
    if (line.utterance.text.find("saying") != std::string::npos) resumed = line.utterance.text;
  ASSERT_FALSE(resumed.empty()) << "the tour was not resumed";
  // Not the whole stop again: the first sentence had been said before the interruption.
  EXPECT_EQ(resumed.find("We are standing at the Pile Gate"), std::string::npos) << resumed;
  EXPECT_NE(resumed.find("1464"), std::string::npos) << resumed;  // the stop's last sentence is there
}

}  // namespace
}  // namespace dubravka::kiosk

namespace dubravka::kiosk {
namespace {

// A dialogue restarted mid-session (docs/mqtt.md): a kiosk started on the state another one saved goes
// on without greeting the visitor again; a saved state that cannot be used is named and she starts afresh.
TEST(Kiosk, ADialogueResumedFromASavedStateDoesNotGreetTheVisitorAgain) {
  auto kiosk_on = [](const std::string& resume, LocalBus& bus, VirtualClock& clock) {
    KioskOptions options;
    options.script = kTests / "../scripts/dubrovnik.aiml";
    options.timing = "estimated";
    options.realizer = false;
    options.pose_fps = 0;
    options.resume_dialogue = resume;
    return std::make_unique<Kiosk>(bus, clock, options);
  };
  auto greets = [&](const std::string& resume, std::vector<std::string>* warnings, std::string* saved) {
    LocalBus bus;
    VirtualClock clock(TimePoint{} + from_seconds(5));
    std::size_t bml = 0;
    SubscribeOptions now;
    now.delivery = Delivery::Inline;
    auto sub = bus.subscribe("output.bml", [&](const Message&) { ++bml; }, now);
    auto kiosk = kiosk_on(resume, bus, clock);
    if (warnings) *warnings = kiosk->warnings();
    bus.publish(make_message(one_visitor_left(), "test", clock.now(), clock));
    kiosk->tick();
    if (saved) *saved = kiosk->dialogue_snapshot();
    sub.unsubscribe();
    return bml;  // the BML she sent for the visitor
  };
  std::string saved;
  // The first kiosk's line is published when its speech starts, which needs a realizer; the BML is
  // enough here: a greeting is a dialogue.utterance waiting for its speech in the adapter's state.
  ASSERT_GE(greets("", nullptr, &saved), 1u);
  ASSERT_NE(saved.find("Hello and welcome"), std::string::npos) << saved;
  // On the saved state the same picture is nothing new: nothing is sent, the state stays as saved.
  std::string after;
  EXPECT_EQ(greets(saved, nullptr, &after), 0u);
  EXPECT_EQ(after, saved);
  for (const std::string& bad : {std::string("{not json"), std::string(R"({"format":"dubravka.dialogue.adapter/1"})")}) {
    std::vector<std::string> warnings;
    std::string fresh;
    EXPECT_GE(greets(bad, &warnings, &fresh), 1u);
    ASSERT_EQ(warnings.size(), 1u) << bad;
    EXPECT_NE(warnings[0].find("the saved dialogue state cannot be used ("), std::string::npos) << warnings[0];
    EXPECT_NE(warnings[0].find("): the dialogue starts afresh"), std::string::npos) << warnings[0];
    EXPECT_NE(fresh.find("Hello and welcome"), std::string::npos) << "a fresh start greets: " << bad;
  }
}

}  // namespace
}  // namespace dubravka::kiosk
