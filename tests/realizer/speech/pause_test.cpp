// Her voice pauses with its block (a visitor's barge-in: a high-priority block pauses her line, his
// result ends that block with bmla:interrupt) and goes on from the same sample: in the timeline (the
// WAV and the kiosk's video) and the mouth.
#include <gtest/gtest.h>

#include <cmath>

#include "dubravka/core/clock.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "dubravka/realizer/speech/speech_engine.hpp"

namespace dubravka::realizer::speech {
namespace {

constexpr const char* kLine =
    "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"line\"><speech id=\"s1\"><text>We are standing at the Pile "
    "Gate, the western entrance to the old town. Around us run the city walls.</text></speech></bml>";
constexpr const char* kListen =
    "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"listen\"><wait id=\"hold\" max-wait=\"12\"/></bml>";
constexpr const char* kHeard =
    "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" xmlns:bmla=\"http://www.asap-project.org/bmla\" id=\"heard\" "
    "bmla:interrupt=\"listen\"></bml>";

struct PausedLine : ::testing::Test {
  static RealizerOptions from_zero() {
    RealizerOptions options;
    options.epoch = TimePoint{};
    return options;
  }
  static TimePoint at(double s) { return TimePoint{} + from_seconds(s); }
  VirtualClock clock{TimePoint{}};
  std::shared_ptr<SpeechCache> cache = std::make_shared<SpeechCache>();
  std::unique_ptr<SpeechTiming> timing = make_speech_timing(TimingMode::Exact, Voice{}, cache);
  Realizer realizer{clock, *timing, from_zero()};
  SpeechPlayer player{realizer, {Voice{}, TimingMode::Exact, true}, cache};
  // The echo reference as the recognizer gets it (output.audio.block, inline as it subscribes).
  LocalBus bus;
  struct Sent {
    double at, to, from;  // session seconds its samples play over; s into the line
  };
  std::vector<Sent> echo;
  Subscription echo_subscription;

  void SetUp() override {
    player.attach(bus, clock);
    SubscribeOptions inline_options;
    inline_options.delivery = Delivery::Inline;
    echo_subscription = bus.subscribe(std::string(AgentAudio::kType), [this](const Message& m) {
      const auto* a = m.get<AgentAudio>();
      const double from = to_seconds(m.origin - TimePoint{});
      echo.push_back({from, from + static_cast<double>(a->samples.size()) / a->sample_rate, a->from});
    }, inline_options);
  }
  // The kiosk's tick: the realizer's update, then her voice due to the echo reference.
  void tick() {
    realizer.update();
    player.send_echo();
  }
  void run_until(double s) {
    while (auto next = realizer.next_event_time()) {
      if (*next > at(s)) break;
      clock.set(std::max(clock.now(), *next));
      tick();
    }
    for (double t = to_seconds(clock.now() - TimePoint{}); t < s; t += 0.1) {
      clock.set(at(t));
      tick();
    }
    clock.set(at(s));
    tick();
  }
  void run_to_end() {
    while (auto next = realizer.next_event_time()) {
      const double t = to_seconds(*next - TimePoint{});
      run_until(std::max(t, to_seconds(clock.now() - TimePoint{}) + 1e-3));
    }
    run_until(to_seconds(clock.now() - TimePoint{}) + 10.0);  // ticks go on after her last line
  }
  // Seconds of the echo reference that play within [from, to).
  double echo_within(double from, double to) const {
    double sum = 0;
    for (const Sent& e : echo) sum += std::max(0.0, std::min(to, e.to) - std::max(from, e.at));
    return sum;
  }
  // Paused at 1 s for 2 s: the visitor's result comes at 3 s.
  void barge_in() {
    realizer.submit(kLine);
    run_until(1.0);
    realizer.submit(kListen, BmlPriority::Interrupt);
    run_until(3.0);
    realizer.submit(kHeard, BmlPriority::Merge);
    run_to_end();
  }
  // The same pause, but an answer replaces the paused line before the visitor's result.
  void pause_then_replace() {
    realizer.submit(kLine);
    run_until(1.0);
    realizer.submit(kListen, BmlPriority::Interrupt);
    run_until(2.5);
    realizer.submit("<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"answer\" composition=\"REPLACE\"><speech "
                    "id=\"s1\"><text>Yes?</text></speech></bml>");
    run_until(3.0);
    realizer.submit(kHeard, BmlPriority::Merge);
    run_to_end();
  }
};

double energy(const AudioBuffer& a, double from, double to) {
  double e = 0;
  for (auto i = static_cast<std::size_t>(from * a.sample_rate); i < a.samples.size() && i < to * a.sample_rate; ++i)
    e += double(a.samples[i]) * a.samples[i];
  return e;
}

TEST_F(PausedLine, HerVoiceIsSilentInThePauseAndGoesOnFromTheSameSample) {
  barge_in();
  const auto spoken = player.spoken();
  ASSERT_EQ(spoken.size(), 1u);
  const SpokenSpeech& s = spoken[0];
  ASSERT_GT(s.duration(), 4.0);
  EXPECT_FALSE(s.cut);
  EXPECT_FALSE(s.paused);
  ASSERT_EQ(s.pieces.size(), 2u);
  EXPECT_NEAR(s.pieces[0].to, 1.0, 1e-6);
  EXPECT_NEAR(s.pieces[1].at, 3.0, 1e-6);
  EXPECT_NEAR(s.heard(), s.duration(), 1e-6);
  const AudioBuffer timeline = player.timeline();
  const int rate = timeline.sample_rate;
  ASSERT_EQ(s.sample_rate(), rate);
  EXPECT_GT(energy(timeline, 0.2, 1.0), 0.0);
  EXPECT_EQ(energy(timeline, 1.0, 3.0), 0.0) << "her voice plays on under the visitor who cut in";
  // From 3 s on, the line's rest: sample for sample what 1 s of it had reached.
  ASSERT_GE(timeline.samples.size(), static_cast<std::size_t>(3 * rate) + s.samples().size() - static_cast<std::size_t>(rate));
  std::size_t differ = 0;
  for (std::size_t i = static_cast<std::size_t>(rate); i < s.samples().size(); ++i)
    differ += timeline.samples[i + 2 * static_cast<std::size_t>(rate)] != s.samples()[i];
  EXPECT_EQ(differ, 0u);
  EXPECT_NEAR(timeline.duration(), s.duration() + 2.0, 0.01);
  // The mouth: closed in the pause, moving again after it, and where the voice is.
  for (double t = 1.01; t < 3.0; t += 0.1) EXPECT_EQ(player.mouth(t).visemes[kSil], 1.0f) << t;
  int moving = 0;
  for (double t = 3.0; t < 3.0 + s.duration() - 1.0; t += 0.1) {
    const MouthFrame m = player.mouth(t), heard = s.lips.at(t - 2.0);
    moving += m.visemes[kSil] < 0.9f;
    EXPECT_EQ(m.visemes, heard.visemes) << t;
  }
  EXPECT_GT(moving, 10);
}

// The echo reference (what the recognizer subtracts as her own voice) follows what is heard: nothing in
// the pause (beyond what was sent ahead), the rest of the line after it, on the resumed timing.
TEST_F(PausedLine, TheEchoReferenceHoldsNothingOfThePauseAndTheRestAfterIt) {
  barge_in();
  const auto spoken = player.spoken();
  ASSERT_EQ(spoken.size(), 1u);
  const double ahead = SpeechPlayer::Options{}.echo_ahead, duration = spoken[0].duration();
  ASSERT_FALSE(echo.empty());
  EXPECT_EQ(echo.front().from, 0.0);
  EXPECT_NEAR(echo_within(0.0, 1.0), 1.0, 0.02);
  EXPECT_LE(echo_within(1.0, 3.0), ahead) << "the reference holds the line on through the pause";
  EXPECT_EQ(echo_within(1.0 + ahead + 0.011, 3.0), 0.0);
  EXPECT_NEAR(echo_within(3.0, 3.0 + duration), duration - 1.0, 0.02) << "the rest after the resume";
  EXPECT_NEAR(echo_within(0.0, 100.0), duration + std::min(ahead, 1.0), 0.03);
}

TEST_F(PausedLine, ALinePausedAndThenReplacedIsHeardOnlyToThePause) {
  pause_then_replace();
  const auto spoken = player.spoken();
  ASSERT_EQ(spoken.size(), 2u);
  ASSERT_TRUE(spoken[0].cut);
  EXPECT_NEAR(spoken[0].heard(), 1.0, 1e-6);
  const AudioBuffer timeline = player.timeline();
  const double yes_end = spoken[1].end();
  EXPECT_EQ(energy(timeline, 1.0, spoken[1].start), 0.0);
  EXPECT_EQ(energy(timeline, yes_end + 0.01, timeline.duration() + 1), 0.0) << "the replaced line came back after the answer";
  EXPECT_EQ(player.mouth(yes_end + 0.5).visemes[kSil], 1.0f);
}

// A line paused and then replaced: its reference ends with the pause (and what was sent ahead of it).
TEST_F(PausedLine, TheEchoReferenceOfALineCutHoldsNoSamplesAfterTheCut) {
  pause_then_replace();
  const auto spoken = player.spoken();
  ASSERT_EQ(spoken.size(), 2u);
  const double ahead = SpeechPlayer::Options{}.echo_ahead;
  EXPECT_EQ(echo_within(1.0 + ahead + 0.011, spoken[1].start), 0.0) << "her cut line is in the reference";
  EXPECT_NEAR(echo_within(spoken[1].start, 100.0), spoken[1].duration(), 0.02) << "the answer, and nothing more";
}

}  // namespace
}  // namespace dubravka::realizer::speech
