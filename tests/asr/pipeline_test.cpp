// The recognizer on the bus, with its sources: messages and their fields, grammar switching,
// collisions, a device failing mid-utterance, PortAudio without any sound device (this machine), and
// each utterance answered after its own end of speech (how long after: bench_asr).
#include <gtest/gtest.h>

#include <algorithm>
#include <mutex>
#include <thread>

#include "asr_test_support.hpp"
#include "nonspeech.hpp"
#include "dubravka/asr/capture.hpp"
#include "dubravka/asr/pipeline.hpp"
#include "dubravka/asr/portaudio_source.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/message.hpp"
#include "dubravka/kiosk/state_recognition.hpp"

using namespace dubravka;
using namespace dubravka::asr;
using namespace dubravka::asr::testing;

namespace {

const char* kGrammar = "#JSGF V1.0;\ngrammar t;\npublic <s> = how high are the walls | where is the cathedral | yes | no | who is saint blaise;\n";

RecognitionGrammar grammar(const std::string& name, const std::string& jsgf) {
  RecognitionGrammar g;
  g.name = name;
  g.jsgf = jsgf;
  return g;
}

struct Recorder {
  std::mutex mutex;
  std::vector<Message> messages;
  std::vector<Subscription> subs;
  explicit Recorder(Bus& bus) {
    SubscribeOptions o;
    o.delivery = Delivery::Inline;
    for (auto p : {"input.speech.*", "input.source.status"})
      subs.push_back(bus.subscribe(p, [this](const Message& m) {
        std::lock_guard lock(mutex);
        messages.push_back(m);
      }, o));
  }
  std::vector<Message> of(const std::string& type) {
    std::lock_guard lock(mutex);
    std::vector<Message> out;
    for (auto& m : messages)
      if (m.type == type) out.push_back(m);
    return out;
  }
};

// A visitor's speech in their own microphone, and the same 12 dB down in the other one.
std::pair<Samples, Samples> two_mics(const Samples& left_speech, const Samples& right_speech) {
  Samples l = left_speech, r = right_speech;
  const std::size_t n = std::max(l.size(), r.size());
  l.resize(n, 0);
  r.resize(n, 0);
  return {add_noise(mix(l, r, -12, 0.002), 35, 1), add_noise(mix(r, l, -12, 0.002), 35, 2)};
}

}  // namespace

TEST(AsrPipeline, WhoSaidWhatOnTheBus) {
  LocalBus bus;
  VirtualClock clock;
  Recorder rec(bus);
  AsrPipeline asr(bus, clock);
  asr.set_grammar(grammar("Tour", kGrammar));
  Samples q1 = pad(trim(speak("how high are the walls", {"en-us", 150, 50})), 0.8, 1.5);
  Samples q2 = pad(trim(speak("who is saint blaise", {"en-us+f3", 170, 60})), 0.2, 1.2);
  Samples left = q1;
  left.resize(left.size() + q2.size(), 0);
  Samples right(q1.size(), 0);
  right.insert(right.end(), q2.begin(), q2.end());
  auto [l, r] = two_mics(left, right);
  Capture cap(bus, clock);
  cap.add(std::make_unique<MemorySource>(l, SourceSpec{"left", "left"}));
  cap.add(std::make_unique<MemorySource>(r, SourceSpec{"right", "right"}));
  cap.start();
  cap.wait_files();
  asr.finish();
  auto activity = rec.of("input.speech.activity");
  ASSERT_EQ(activity.size(), 4u);
  EXPECT_EQ(activity[0].get<SpeechActivity>()->area, "left");
  EXPECT_TRUE(activity[0].get<SpeechActivity>()->speaking);
  EXPECT_FALSE(activity[1].get<SpeechActivity>()->speaking);
  EXPECT_EQ(activity[2].get<SpeechActivity>()->area, "right");
  EXPECT_NEAR(to_seconds(activity[0].origin - TimePoint{}), 0.8, 0.12);
  auto recognized = rec.of("input.speech.recognized");
  ASSERT_EQ(recognized.size() + rec.of("input.speech.unrecognized").size(), 2u);
  ASSERT_EQ(recognized.size(), 2u);
  std::sort(recognized.begin(), recognized.end(), [](auto& a, auto& b) { return a.origin < b.origin; });
  const auto* r1 = recognized[0].get<SpeechRecognized>();
  EXPECT_EQ(r1->area, "left");
  EXPECT_EQ(r1->text, "how high are the walls");
  EXPECT_EQ(r1->grammar, "Tour");
  ASSERT_EQ(r1->words.size(), 5u);
  EXPECT_EQ(r1->words[0].word, "how");
  EXPECT_LT(r1->words[0].start, 0.2);
  EXPECT_LE(r1->words.back().end, r1->duration + 0.2);
  EXPECT_GT(r1->confidence, 0.0);
  EXPECT_EQ(recognized[0].origin, activity[0].origin);  // origin = the utterance's start
  const auto* r2 = recognized[1].get<SpeechRecognized>();
  EXPECT_EQ(r2->area, "right");
  EXPECT_EQ(r2->text, "who is saint blaise");
  EXPECT_TRUE(rec.of("input.speech.collision").empty());
  // JSON as in the event log.
  EXPECT_EQ(recognized[0].payload_json()["area"], "left");
}

TEST(AsrPipeline, CollisionIsReportedInsteadOfTwoAnswers) {
  LocalBus bus;
  VirtualClock clock;
  Recorder rec(bus);
  AsrPipeline asr(bus, clock);
  asr.set_grammar(grammar("Tour", kGrammar));
  auto [l, r] = two_mics(pad(trim(speak("how high are the walls", {"en-us", 150, 50})), 0.8, 1.0),
                         pad(trim(speak("where is the cathedral", {"en-us+f3", 160, 60})), 1.0, 1.0));
  Capture cap(bus, clock);
  cap.add(std::make_unique<MemorySource>(l, SourceSpec{"left", "left"}));
  cap.add(std::make_unique<MemorySource>(r, SourceSpec{"right", "right"}));
  cap.start();
  cap.wait_files();
  asr.finish();
  ASSERT_EQ(rec.of("input.speech.collision").size(), 1u);
  EXPECT_GT(rec.of("input.speech.collision")[0].get<SpeechCollision>()->overlap, 0.5);
  EXPECT_TRUE(rec.of("input.speech.recognized").empty());
  EXPECT_EQ(asr.stats().collisions, 1);
}

TEST(AsrPipeline, GrammarsSwitchBetweenUtterancesAndABadOneIsRefused) {
  LocalBus bus;
  VirtualClock clock;
  Recorder rec(bus);
  AsrPipeline asr(bus, clock);
  auto say = [&](const std::string& text, int index) {
    Samples s = add_noise(pad(trim(speak(text, {"en-us", 150, 50})), 0.6, 1.0), 35, 5);
    MemorySource src(s, {"left", "left"}, TimePoint{} + std::chrono::seconds(10 * index));
    src.open();
    while (auto c = src.read()) {
      AudioBlock b;
      b.microphone = "left";
      b.area = "left";
      b.first_sample = c->first_sample;
      b.samples = c->samples;
      bus.publish(make_message(std::move(b), "mic.left", c->time, clock));
    }
    asr.finish();
  };
  bus.publish(make_message(grammar("YesNo", "#JSGF V1.0;\ngrammar yn;\npublic <s> = yes | no;\n"), "dialogue", clock.now(), clock));
  say("yes", 0);
  bus.publish(make_message(grammar("Broken", "#JSGF V1.0;\ngrammar b;\npublic <s> = (where;\n"), "dialogue", clock.now(), clock));
  EXPECT_EQ(asr.stats().grammar_errors, 1);
  say("no", 1);
  bus.publish(make_message(grammar("Tour", kGrammar), "dialogue", clock.now(), clock));
  say("where is the cathedral", 2);
  auto r = rec.of("input.speech.recognized");
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].get<SpeechRecognized>()->text, "yes");
  EXPECT_EQ(r[0].get<SpeechRecognized>()->grammar, "YesNo");
  EXPECT_EQ(r[1].get<SpeechRecognized>()->text, "no");
  EXPECT_EQ(r[1].get<SpeechRecognized>()->grammar, "YesNo");  // the broken grammar was refused
  EXPECT_EQ(r[2].get<SpeechRecognized>()->text, "where is the cathedral");
  EXPECT_EQ(r[2].get<SpeechRecognized>()->grammar, "Tour");
}

TEST(AsrPipeline, OutOfGrammarSpeechIsUnrecognized) {
  LocalBus bus;
  VirtualClock clock;
  Recorder rec(bus);
  AsrPipeline asr(bus, clock);
  asr.set_grammar(grammar("Tour", tour_grammar()));
  Capture cap(bus, clock);
  cap.add(std::make_unique<MemorySource>(add_noise(pad(librispeech_clips().at(1).samples, 0.5, 1.0), 40, 1), SourceSpec{"left", "left"}));
  cap.start();
  cap.wait_files();
  asr.finish();
  auto u = rec.of("input.speech.unrecognized");
  for (auto& m : rec.of("input.speech.recognized")) std::cout << "  recognized: " << m.payload_json().dump() << "\n";
  ASSERT_GE(u.size(), 1u);
  EXPECT_TRUE(rec.of("input.speech.recognized").empty());
  EXPECT_EQ(u[0].get<SpeechUnrecognized>()->area, "left");
  EXPECT_EQ(u[0].get<SpeechUnrecognized>()->grammar, "Tour");
  EXPECT_GT(u[0].get<SpeechUnrecognized>()->duration, 2.0);
}

TEST(AsrPipeline, ADeviceFailingMidUtteranceIsReportedRetriedAndTheOtherGoesOn) {
  LocalBus bus;
  SystemClock clock;
  Recorder rec(bus);
  AsrPipeline asr(bus, clock);
  asr.set_grammar(grammar("Tour", kGrammar));
  // Left: a live device that dies in the middle of "how high are the walls" and comes back.
  Samples left = add_noise(pad(trim(speak("how high are the walls", {"en-us", 150, 50})), 0.5, 1.0), 35, 1);
  Samples right = add_noise(pad(trim(speak("who is saint blaise", {"en-us", 150, 50})), 2.5, 0.5), 35, 2);  // after the left
  const TimePoint t0 = clock.now();
  CaptureOptions co;
  co.retry = std::chrono::milliseconds(100);
  Capture cap(bus, clock, co);
  // Both are paced like real devices, so neither races ahead of the other.
  auto left_mic = std::make_unique<MemorySource>(left, SourceSpec{"left", "left"}, t0, std::chrono::milliseconds(20), 16000, true);
  auto right_mic = std::make_unique<MemorySource>(right, SourceSpec{"right", "right"}, t0, std::chrono::milliseconds(20), -1, true);
  left_mic->pace_with(clock);
  right_mic->pace_with(clock);
  cap.add(std::move(left_mic));
  cap.add(std::move(right_mic));
  cap.start();
  cap.wait_files();
  // The live sources run to their ends, then report Ended.
  for (int i = 0; i < 400 && rec.of("input.source.status").size() < 6; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  cap.stop();
  asr.finish();
  std::vector<SourceStatus::State> left_states;
  std::string failure;
  for (auto& m : rec.of("input.source.status")) {
    auto* s = m.get<SourceStatus>();
    if (s->device != "mic.left") continue;
    left_states.push_back(s->state);
    if (s->state == SourceStatus::State::Failed) failure = s->detail;
  }
  ASSERT_GE(left_states.size(), 3u);
  EXPECT_EQ(left_states[0], SourceStatus::State::Started);
  EXPECT_EQ(left_states[1], SourceStatus::State::Failed);
  EXPECT_EQ(left_states[2], SourceStatus::State::Recovered);
  EXPECT_NE(failure.find("stopped delivering"), std::string::npos);
  EXPECT_EQ(cap.stats().failures, 1);
  EXPECT_EQ(cap.stats().recoveries, 1);
  // The right visitor is recognized; the left utterance was cut off at the failure and says so.
  bool right_ok = false;
  for (auto& m : rec.of("input.speech.recognized"))
    if (m.get<SpeechRecognized>()->area == "right" && m.get<SpeechRecognized>()->text == "who is saint blaise") right_ok = true;
  EXPECT_TRUE(right_ok);
  int left_ends = 0;
  for (auto& m : rec.of("input.speech.activity"))
    if (m.get<SpeechActivity>()->area == "left" && !m.get<SpeechActivity>()->speaking) ++left_ends;
  EXPECT_GE(left_ends, 1);
  if (left_ends < 1)
    for (auto& m : rec.messages) std::cout << m.type << " " << m.payload_json().dump() << "\n";
}

// This machine has no sound device: PortAudio capture must fail clearly, be retried, and not stop
// the other microphone.
TEST(AsrPipeline, PortAudioWithoutTheDeviceFailsGracefully) {
  std::string error;
  auto devices = list_input_devices(&error);
  std::cout << "PortAudio input devices: " << devices.size() << (error.empty() ? "" : " (" + error + ")") << "\n";
  LocalBus bus;
  SystemClock clock;
  Recorder rec(bus);
  AsrPipeline asr(bus, clock);
  asr.set_grammar(grammar("Tour", kGrammar));
  CaptureOptions co;
  co.retry = std::chrono::milliseconds(100);
  Capture cap(bus, clock, co);
  PortAudioOptions pa;
  pa.device = "no such microphone 8a1f";
  cap.add(std::make_unique<PortAudioSource>(SourceSpec{"left", "left"}, pa, clock));
  cap.add(std::make_unique<MemorySource>(add_noise(pad(trim(speak("yes", {"en-us", 150, 50})), 0.5, 1.0), 35, 1), SourceSpec{"right", "right"}, clock.now()));
  cap.start();
  cap.wait_files();
  std::this_thread::sleep_for(std::chrono::milliseconds(450));
  cap.stop();
  asr.finish();
  auto status = rec.of("input.source.status");
  std::string detail;
  for (auto& m : status)
    if (m.get<SourceStatus>()->device == "mic.left" && m.get<SourceStatus>()->state == SourceStatus::State::Failed) detail = m.get<SourceStatus>()->detail;
  EXPECT_FALSE(detail.empty());
  EXPECT_TRUE(detail.find("no input device matching 'no such microphone 8a1f'") != std::string::npos || detail.find("PortAudio") != std::string::npos)
      << detail;
  EXPECT_GE(cap.stats().failures, 3) << "retried";
  auto r = rec.of("input.speech.recognized");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].get<SpeechRecognized>()->text, "yes");
  EXPECT_EQ(r[0].get<SpeechRecognized>()->area, "right");
}

// Microphone audio delivered at its real pace: the recognition message follows the end of speech
// by the end-of-speech silence plus the decoding time.
// Every utterance delivered in real time gets its result after its own end of speech. How long after
// is a speed figure: bench_asr BM_LatencyFromTheEndOfSpeech measures it.
TEST(AsrPipeline, EachUtteranceInRealTimeGetsItsResultAfterItsEnd) {
  LocalBus bus;
  SystemClock clock;
  Recorder rec(bus);
  AsrOptions options;
  options.endpoint.end_silence = 0.5;
  AsrPipeline asr(bus, clock, options);
  asr.set_grammar(grammar("Tour", kGrammar));
  asr.add_microphone("left", "left");
  speak_into_microphone(bus, clock, questions_in_a_row({"yes", "how high are the walls", "no", "where is the cathedral", "who is saint blaise"}), "left");
  asr.finish();
  auto ends = rec.of("input.speech.activity");
  std::vector<TimePoint> speech_end;
  for (auto& m : ends)
    if (!m.get<SpeechActivity>()->speaking) speech_end.push_back(m.origin);
  std::vector<Message> results = rec.of("input.speech.recognized");
  for (auto& m : rec.of("input.speech.unrecognized")) results.push_back(m);
  std::sort(results.begin(), results.end(), [](auto& a, auto& b) { return a.origin < b.origin; });
  ASSERT_EQ(results.size(), speech_end.size());
  ASSERT_EQ(results.size(), 5u);
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_GE(results[i].created, speech_end[i] + std::chrono::milliseconds(500)) << "result " << i << " before its end silence passed";
    if (i + 1 < results.size()) {
      EXPECT_LT(results[i].created, speech_end[i + 1]) << "result " << i << " came only after the next utterance ended";
    }
  }
}

TEST(AsrPipeline, AWorkerDecodesDuringTheEndSilenceAndPublishesTheSameResultAtTheEndpoint) {
  const std::vector<std::string> questions{"how high are the walls", "who is saint blaise", "yes"};
  std::vector<std::vector<std::string>> texts;
  for (bool ahead : {false, true}) {
    LocalBus bus;
    SystemClock clock;
    Recorder rec(bus);
    AsrOptions options;
    options.decode_ahead = ahead;
    AsrPipeline asr(bus, clock, options);
    asr.set_grammar(grammar("Tour", kGrammar));
    asr.add_microphone("left", "left");
    speak_into_microphone(bus, clock, questions_in_a_row(questions), "left");
    asr.finish();
    std::vector<TimePoint> speech_end;
    for (auto& m : rec.of("input.speech.activity"))
      if (!m.get<SpeechActivity>()->speaking) speech_end.push_back(m.origin);
    auto results = rec.of("input.speech.recognized");
    ASSERT_EQ(results.size(), questions.size()) << (ahead ? "ahead" : "at the endpoint");
    ASSERT_EQ(speech_end.size(), questions.size());
    std::vector<std::string> heard;
    for (std::size_t i = 0; i < results.size(); ++i) {
      heard.push_back(results[i].get<SpeechRecognized>()->text);
      // Never before the end silence has passed: the visitor might have gone on.
      EXPECT_GE(results[i].created, speech_end[i] + std::chrono::milliseconds(500)) << "result " << i;
    }
    texts.push_back(heard);
    EXPECT_EQ(asr.stats().decoded_ahead, ahead ? static_cast<int>(questions.size()) : 0);
  }
  EXPECT_EQ(texts[0], texts[1]);
  EXPECT_EQ(texts[1], questions);
}

TEST(AsrPipeline, AWorkerTakesANewGrammarBeforeAnyoneSpeaks) {
  // The dialogue sends the grammar with the agent's question; building it (the Tour state's language
  // model: 0.3-0.7 s) must not wait for the visitor's answer to end.
  LocalBus bus;
  SystemClock clock;
  AsrPipeline asr(bus, clock);
  asr.add_microphone("left", "left");
  asr.add_microphone("right", "right");
  asr.set_grammar(grammar("Tour", kGrammar));
  for (int i = 0; i < 600 && asr.stats().grammars_taken < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(asr.stats().grammars_taken, 2) << "each channel's recognizer, with no audio yet";
  asr.finish();
}

TEST(AsrPipeline, EveryEndOfSpeechGetsOneResultEvenNoneSpeech) {
  // A question, a cough and a 90 ms knock on one microphone: three ends of speech activity, each
  // followed by one of recognized, unrecognized or ignored (the dialogue waits for it, so it must come).
  LocalBus bus;
  VirtualClock clock;
  Recorder rec(bus);
  SubscribeOptions o;
  o.delivery = Delivery::Inline;
  std::vector<std::string> ignored;
  auto sub = bus.subscribe("input.speech.ignored", [&](const Message& m) { ignored.push_back(m.get<SpeechIgnored>()->reason); }, o);
  AsrOptions options;
  options.endpoint.min_speech = 0.2;  // the knock is under it, the cough above
  AsrPipeline asr(bus, clock, options);
  asr.set_grammar(kiosk::state_recognition(std::string(DUBRAVKA_TEST_DATA) + "/../../scripts/dubrovnik.aiml", "Tour"));
  Samples left = pad(trim(speak("how high are the walls", {"en-us", 150, 50})), 0.8, 1.5);
  for (auto& s : non_speech_sounds(1))
    if (s.kind == "cough") left.insert(left.end(), s.samples.begin(), s.samples.end());
  Samples knock(static_cast<std::size_t>(0.09 * 16000));
  for (std::size_t i = 0; i < knock.size(); ++i) knock[i] = static_cast<std::int16_t>((i * 7919 % 2001) * 10 - 10000);
  left.insert(left.end(), knock.begin(), knock.end());
  left = pad(left, 0, 1.5);
  auto [l, r] = two_mics(left, Samples(left.size(), 0));
  Capture cap(bus, clock);
  cap.add(std::make_unique<MemorySource>(l, SourceSpec{"left", "left"}));
  cap.add(std::make_unique<MemorySource>(r, SourceSpec{"right", "right"}));
  cap.start();
  cap.wait_files();
  asr.finish();
  int ends = 0;
  for (auto& m : rec.of("input.speech.activity")) ends += m.get<SpeechActivity>()->speaking ? 0 : 1;
  const auto results = rec.of("input.speech.recognized").size() + rec.of("input.speech.unrecognized").size() + ignored.size();
  EXPECT_EQ(ends, 3);
  EXPECT_EQ(static_cast<std::size_t>(ends), results);
  EXPECT_EQ(rec.of("input.speech.recognized").size() + rec.of("input.speech.unrecognized").size(), 1u) << "the question";
  EXPECT_NE(std::find(ignored.begin(), ignored.end(), "non-speech"), ignored.end()) << "the cough";
  EXPECT_NE(std::find(ignored.begin(), ignored.end(), "too short"), ignored.end()) << "the knock; ignored: " << ::testing::PrintToString(ignored);
}
