// Voice activity, endpointing, speaker attribution with crosstalk, collisions and self-voice
// suppression, on espeak-ng speech mixed here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "asr_test_support.hpp"
#include "dubravka/asr/audio.hpp"

using namespace dubravka;
using namespace dubravka::asr;
using namespace dubravka::asr::testing;

namespace {

const std::vector<std::string> kSentences = {"how high are the walls", "where is the rectors palace", "who is saint blaise",
                                             "what is your name", "can you repeat that", "how long is stradun",
                                             "tell me about the history of the city", "yes", "no thank you", "goodbye"};

Samples voice_of(int i) {
  const auto voices = tour_voices();
  return trim(speak(kSentences[static_cast<std::size_t>(i) % kSentences.size()], voices[static_cast<std::size_t>(i / 3) % voices.size()]));
}

double seconds(TimePoint t) { return to_seconds(t - TimePoint{}); }

}  // namespace

TEST(Endpointer, OneUtteranceWithItsStartAndEnd) {
  Samples s = voice_of(0);
  ASSERT_FALSE(s.empty()) << "espeak-ng is needed";
  Samples a = add_noise(pad(scale(s, -6), 1.0, 1.5), 30, 1);
  Endpointer ep;
  ep.add_channel("left", "left");
  auto ev = feed(ep, {a});
  ASSERT_EQ(count(ev, EndpointEvent::Kind::Utterance), 1);
  ASSERT_EQ(count(ev, EndpointEvent::Kind::SpeechStart), 1);
  ASSERT_EQ(count(ev, EndpointEvent::Kind::SpeechEnd), 1);
  const Utterance* u = nullptr;
  for (auto& e : ev)
    if (e.utterance) u = &*e.utterance;
  // The clip is trimmed: the speech spans its length.
  const double clip = static_cast<double>(s.size()) / 16000;
  EXPECT_NEAR(seconds(u->start), 1.0, 0.15);
  EXPECT_NEAR(seconds(u->end), 1.0 + clip, 0.1);
  EXPECT_EQ(u->area, "left");
  EXPECT_GT(u->lead_in, 0.1);
  // The utterance's audio holds the lead-in, the speech and a short tail.
  EXPECT_NEAR(static_cast<double>(u->samples.size()) / 16000, u->lead_in + to_seconds(u->end - u->start) + 0.15, 0.05);
}

TEST(Endpointer, EndOfSpeechSilenceIsConfigurable) {
  // Two phrases with a 0.35 s pause: one utterance with 0.5 s end silence, two with 0.25 s.
  Samples w1 = voice_of(7), w2 = voice_of(1);
  Samples two = pad(w1, 0.8, 0);
  Samples gap(static_cast<std::size_t>(0.35 * 16000), 0);
  two.insert(two.end(), gap.begin(), gap.end());
  two.insert(two.end(), w2.begin(), w2.end());
  two = add_noise(pad(two, 0, 1.2), 35, 2);
  for (auto [silence, expected] : std::vector<std::pair<double, int>>{{0.5, 1}, {0.25, 2}}) {
    EndpointerOptions o;
    o.end_silence = silence;
    Endpointer ep(o);
    ep.add_channel("left", "left");
    auto ev = feed(ep, {two});
    EXPECT_EQ(count(ev, EndpointEvent::Kind::Utterance), expected) << "end silence " << silence;
    // The end is declared end_silence after the last speech frame.
    for (auto& e : ev)
      if (e.kind == EndpointEvent::Kind::SpeechEnd) {
        EXPECT_GT(seconds(e.time), 0.8);
      }
  }
}

TEST(Endpointer, StationaryNoiseAndSilenceAreNotSpeech) {
  for (double level : {-50.0, -35.0, -25.0}) {
    std::mt19937 rng(static_cast<unsigned>(-level));
    std::normal_distribution<double> n(0, 32768.0 * std::pow(10.0, level / 20));
    Samples noise(16000 * 5);
    for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<std::int16_t>(std::clamp(n(rng) + 0.3 * n(rng) * std::sin(i * 0.04), -32000.0, 32000.0));
    Endpointer ep;
    ep.add_channel("left", "left");
    EXPECT_EQ(count(feed(ep, {noise}), EndpointEvent::Kind::SpeechStart), 0) << "noise at " << level << " dBFS";
  }
  Endpointer ep;
  ep.add_channel("left", "left");
  EXPECT_EQ(count(feed(ep, {Samples(16000 * 3, 0)}), EndpointEvent::Kind::SpeechStart), 0);
}

TEST(Endpointer, SpeechInNoiseIsFound) {
  int found = 0, total = 0;
  for (int i = 0; i < 10; ++i) {
    Samples a = add_noise(pad(voice_of(i), 1.0, 1.0), 10, static_cast<unsigned>(i));
    Endpointer ep;
    ep.add_channel("left", "left");
    auto ev = feed(ep, {a});
    ++total;
    if (count(ev, EndpointEvent::Kind::Utterance) >= 1) ++found;
  }
  EXPECT_EQ(found, total) << "speech at 10 dB SNR";
}

// The figure of the issue: each voice reaches both microphones, 12 dB quieter (and 2 ms later) in
// the other; the speaker is the channel that carries the utterance, and the other carries none.
TEST(Endpointer, SpeakerAttributedWithMinus12dBCrosstalk) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> level(-14, -2);
  int correct = 0, trials = 0;
  for (int i = 0; i < 60; ++i) {
    const int speaker = i % 2;
    Samples s = pad(scale(voice_of(i), level(rng)), 0.8, 1.0);
    Samples own = add_noise(s, 30, static_cast<unsigned>(2 * i));
    Samples other = add_noise(mix(Samples(s.size(), 0), s, -12, 0.002), 18, static_cast<unsigned>(2 * i + 1));
    Endpointer ep;
    ep.add_channel("left", "left");
    ep.add_channel("right", "right");
    auto ev = feed(ep, speaker == 0 ? std::vector<Samples>{own, other} : std::vector<Samples>{other, own});
    ++trials;
    const bool ok = count(ev, EndpointEvent::Kind::Utterance, speaker) >= 1 && count(ev, EndpointEvent::Kind::Utterance, 1 - speaker) == 0 &&
                    count(ev, EndpointEvent::Kind::Collision) == 0;
    if (ok) ++correct;
  }
  const double rate = static_cast<double>(correct) / trials;
  std::cout << "speaker attribution with -12 dB crosstalk: " << correct << "/" << trials << "\n";
  EXPECT_GE(rate, 0.98);
}

TEST(Endpointer, SimultaneousSpeechIsACollision) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> offset(0.0, 0.4), level(-4, 4);
  int detected = 0, trials = 0;
  for (int i = 0; i < 40; ++i) {
    // Both speak at once: the second starts while the first still has at least 0.3 s to go (or,
    // for a short answer, within it).
    Samples va = voice_of(i), vb = voice_of(i + 5);
    const double la = va.size() / 16000.0, lb = vb.size() / 16000.0;
    const double latest = std::max(0.0, std::min(la - 0.3, 0.6));
    const double off = offset(rng) / 0.4 * latest;
    const double shorter = std::min(la - off, lb);
    if (shorter < 0.25) continue;
    Samples a = pad(scale(va, -8 + level(rng)), 0.8, 1.0);
    Samples b = pad(scale(vb, -8 + level(rng)), 0.8 + off, 1.0);
    Samples left = add_noise(mix(a, b, -12, 0.002), 30, static_cast<unsigned>(i));
    Samples right = add_noise(mix(b, a, -12, 0.002), 30, static_cast<unsigned>(i + 100));
    Endpointer ep;
    ep.add_channel("left", "left");
    ep.add_channel("right", "right");
    auto ev = feed(ep, {left, right});
    ++trials;
    if (count(ev, EndpointEvent::Kind::Collision) >= 1) ++detected;
    else std::cout << "  missed: " << kSentences[static_cast<std::size_t>(i) % kSentences.size()] << " + " << kSentences[static_cast<std::size_t>(i + 5) % kSentences.size()] << "\n";
    // The utterances that overlapped are marked as collided (none is decoded as a normal one).
    int collided = 0;
    for (auto& e : ev)
      if (e.utterance && e.utterance->collided) ++collided;
    if (count(ev, EndpointEvent::Kind::Collision) == 1) {
      EXPECT_GE(collided, 1);
    }
  }
  std::cout << "collisions detected: " << detected << "/" << trials << "\n";
  EXPECT_GE(static_cast<double>(detected) / trials, 0.9);
}

TEST(Endpointer, TheAgentsOwnVoiceDoesNotTrigger) {
  // The loudspeaker plays the agent's speech; each microphone hears it 6 dB down (or as loud), 5 ms later.
  Samples agent = pad(voice_of(3), 0.5, 0.2);
  Samples agent2 = voice_of(6);
  agent.insert(agent.end(), agent2.begin(), agent2.end());
  agent = pad(agent, 0, 1.0);
  for (double echo_db : {-6.0, 0.0}) {
  Samples heard = add_noise(mix(Samples(agent.size(), 0), agent, echo_db, 0.005), 30, 4);
  for (bool reference : {true, false}) {
    Endpointer ep;
    ep.add_channel("left", "left");
    if (reference) ep.push_reference(at(0.0), 16000, agent);
    auto ev = feed(ep, {heard});
    if (reference) {
      EXPECT_EQ(count(ev, EndpointEvent::Kind::SpeechStart), 0) << "self-voice suppressed";
      EXPECT_LT(ep.echo_coupling_db(0), echo_db + 4.0);
    } else {
      EXPECT_GE(count(ev, EndpointEvent::Kind::SpeechStart), 1) << "without the reference the agent is heard";
    }
  }
  }
}

TEST(Endpointer, AVisitorTalkingOverTheAgentIsHeard) {
  Samples agent = pad(voice_of(6), 0.3, 3.0);
  Samples user = pad(scale(voice_of(0), 0), 2.0, 1.0);
  Samples heard = add_noise(mix(user, agent, -10, 0.005), 30, 8);
  Endpointer ep;
  ep.add_channel("left", "left");
  ep.push_reference(at(0.0), 16000, agent);
  auto ev = feed(ep, {heard});
  EXPECT_GE(count(ev, EndpointEvent::Kind::Utterance), 1);
}

TEST(Endpointer, AVisitorCuttingInWhileSheSpeaksIsHeardWholeWithOrWithoutEcho) {
  // She talks for several seconds (sentences with pauses, as she does); the visitor cuts in at 3 s, a
  // 8 dB under her loudspeaker level (as in the recorded sessions), and speaks his whole question over her. The gate learns her
  // echo while she speaks alone; it must not learn his voice as her echo and close on him (it did:
  // the coupling rose to his level within 0.2 s and the question was never heard). Rooms: no echo at all
  // (the recorded sessions), a quiet one (-20 dB) and a loud one (-10 dB, the visitor then at her level).
  Samples agent = pad(voice_of(6), 0.3, 0.3);
  for (int k : {1, 3, 5, 2}) {
    Samples more = pad(voice_of(k), 0, 0.3);
    agent.insert(agent.end(), more.begin(), more.end());
  }
  const Samples question = voice_of(0);
  const double start = 3.0, length = static_cast<double>(question.size()) / 16000;
  ASSERT_GT(static_cast<double>(agent.size()) / 16000, start + length + 0.5);
  for (auto [echo_db, visitor_db] : {std::pair{-90.0, -8.0}, {-20.0, -8.0}, {-10.0, 0.0}}) {
    Samples user = pad(scale(question, visitor_db), start, static_cast<double>(agent.size()) / 16000 - start - length);
    Samples heard = add_noise(mix(user, agent, echo_db, 0.005), 30, 8);
    Endpointer ep;
    ep.add_channel("left", "left");
    ep.push_reference(at(0.0), 16000, agent);
    auto ev = feed(ep, {heard});
    const Utterance* u = nullptr;
    for (auto& e : ev)
      if (e.utterance && e.kind == EndpointEvent::Kind::Utterance) u = &*e.utterance;
    EXPECT_EQ(count(ev, EndpointEvent::Kind::Utterance), 1) << "echo " << echo_db << " dB";
    ASSERT_NE(u, nullptr) << "echo " << echo_db << " dB: the visitor was not heard";
    EXPECT_NEAR(seconds(u->start), start, 0.2) << "echo " << echo_db << " dB";
    EXPECT_NEAR(seconds(u->end), start + length, 0.3) << "echo " << echo_db << " dB";
  }
}

TEST(Endpointer, AFailedChannelEndsItsUtteranceAndTheOtherGoesOn) {
  Samples s = pad(voice_of(1), 0.5, 1.0);
  Samples right = add_noise(pad(voice_of(2), 1.0, 1.0), 30, 1);
  Endpointer ep;
  ep.add_channel("left", "left");
  ep.add_channel("right", "right");
  std::vector<EndpointEvent> ev;
  // Left delivers until the middle of its speech, then its device dies.
  const std::size_t cut = 16000 * 1;
  for (std::size_t i = 0; i < right.size(); i += 320) {
    if (i < cut) {
      for (auto& e : ep.push(0, at(i / 16000.0), std::span<const std::int16_t>(s.data() + i, 320))) ev.push_back(std::move(e));
    } else if (i == cut) {
      for (auto& e : ep.close_channel(0)) ev.push_back(std::move(e));
    }
    const std::size_t n = std::min<std::size_t>(320, right.size() - i);
    for (auto& e : ep.push(1, at(i / 16000.0), std::span<const std::int16_t>(right.data() + i, n))) ev.push_back(std::move(e));
  }
  for (auto& e : ep.flush()) ev.push_back(std::move(e));
  EXPECT_EQ(count(ev, EndpointEvent::Kind::SpeechEnd, 0), 1);   // ended at the failure
  EXPECT_EQ(count(ev, EndpointEvent::Kind::Utterance, 1), 1);   // the right user is still heard
}

TEST(Endpointer, AChannelThatNeverDeliversDoesNotHoldTheOtherUp) {
  Endpointer ep;
  ep.add_channel("left", "left");
  ep.add_channel("right", "right");  // no audio ever
  auto ev = feed(ep, {add_noise(pad(voice_of(4), 0.5, 1.0), 30, 3)});
  EXPECT_EQ(count(ev, EndpointEvent::Kind::Utterance, 0), 1);
}

TEST(Endpointer, ATentativeUtteranceCarriesTheSamplesOfTheOneThatEnds) {
  // Two phrases with a 0.35 s pause and 0.5 s end silence: a tentative utterance after each phrase's
  // tail, one utterance at the end, and the last tentative is that utterance sample for sample.
  Samples w1 = voice_of(7), w2 = voice_of(1);
  Samples two = pad(w1, 0.8, 0);
  Samples gap(static_cast<std::size_t>(0.35 * 16000), 0);
  two.insert(two.end(), gap.begin(), gap.end());
  two.insert(two.end(), w2.begin(), w2.end());
  two = add_noise(pad(two, 0, 1.2), 35, 2);
  EndpointerOptions o;
  o.speculate_after = o.tail;
  Endpointer ep(o);
  ep.add_channel("left", "left");
  auto ev = feed(ep, {two});
  ASSERT_EQ(count(ev, EndpointEvent::Kind::Utterance), 1);
  ASSERT_EQ(count(ev, EndpointEvent::Kind::Tentative), 2);
  const Utterance *tentative = nullptr, *final = nullptr, *first = nullptr;
  TimePoint tentative_at, final_at;
  for (auto& e : ev) {
    if (e.kind == EndpointEvent::Kind::Tentative) {
      if (!first) first = &*e.utterance;
      tentative = &*e.utterance;
      tentative_at = e.time;
    }
    if (e.kind == EndpointEvent::Kind::Utterance) final = &*e.utterance, final_at = e.time;
  }
  EXPECT_LT(first->samples.size(), final->samples.size());  // the speaker went on after the first
  EXPECT_EQ(tentative->start, final->start);
  EXPECT_EQ(tentative->end, final->end);
  EXPECT_EQ(tentative->samples, final->samples);
  EXPECT_EQ(tentative->collided, final->collided);
  // Handed on 0.35 s before the end is declared (0.5 s of silence against the 0.15 s tail).
  EXPECT_NEAR(to_seconds(final_at - TimePoint{}) + 0.5 - to_seconds(tentative_at - TimePoint{}), 0.35, 0.02);
  // Off by default.
  Endpointer plain;
  plain.add_channel("left", "left");
  EXPECT_EQ(count(feed(plain, {two}), EndpointEvent::Kind::Tentative), 0);
}
