// ASR benchmarks. The figure of the issue: real-time factor of whole-utterance decoding with both
// channels decoding at once (one decoder each, as AsrPipeline runs them), target < 0.1 each.
// Also: the endpointer's cost per second of two-channel audio, and the time from the end of speech
// to the recognition message on the bus (target: median under 300 ms beyond the end silence).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>
#include <mutex>
#include <thread>

#include "../../tests/asr/speech_corpus.hpp"
#include "dubravka/asr/endpointer.hpp"
#include "dubravka/asr/pipeline.hpp"
#include "dubravka/asr/recognizer.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/kiosk/state_recognition.hpp"

using namespace dubravka;
using namespace dubravka::asr;
using namespace dubravka::asr::testing;

namespace {

RecognizerOptions recognizer_options;  // from --asr-option

RecognitionGrammar tour() {
  RecognitionGrammar g;
  g.name = "Tour";
  g.jsgf = tour_grammar();
  return g;
}

// An utterance as the endpointer hands it on: lead-in, speech, tail.
Samples utterance(const std::string& text, const Voice& v) { return add_noise(pad(trim(speak(text, v)), 0.25, 0.15), 30, 1); }

// The kiosk's own recognition in the script's Tour state: its JSGF and the open-vocabulary language
// model built from the patterns and example questions (issue 18).
RecognitionGrammar tour_state() { return kiosk::state_recognition(DUBRAVKA_SOURCE_DIR "/scripts/dubrovnik.aiml", "Tour"); }

void decode_both(benchmark::State& state, const std::vector<std::string>& left_texts, const std::vector<std::string>& right_texts,
                 const RecognitionGrammar& grammar = tour()) {
  Recognizer left(recognizer_options), right(recognizer_options);
  left.set_grammar(grammar);
  right.set_grammar(grammar);
  std::vector<Samples> l, r;
  double audio = 0;
  for (auto& t : left_texts) {
    l.push_back(utterance(t, {"en-us", 150, 50}));
    audio += l.back().size() / 16000.0;
  }
  for (auto& t : right_texts) r.push_back(utterance(t, {"en-us+f3", 170, 60}));
  double cpu_l = 0, cpu_r = 0, audio_l = 0, audio_r = 0;
  for (auto _ : state) {
    std::thread tr([&] {
      for (auto& s : r) {
        auto d = right.decode(s);
        cpu_r += d.cpu_seconds;
        audio_r += d.audio_seconds;
      }
    });
    for (auto& s : l) {
      auto d = left.decode(s);
      cpu_l += d.cpu_seconds;
      audio_l += d.audio_seconds;
    }
    tr.join();
  }
  // rtf_wall: wall time over audio while both channels decode; rtf_cpu_*: CPU per channel (its
  // grammar decoder and its phone-loop decoder) over that channel's audio.
  state.counters["rtf_wall"] = benchmark::Counter(audio * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["rtf_cpu_left"] = cpu_l / std::max(audio_l, 1e-9);
  state.counters["rtf_cpu_right"] = cpu_r / std::max(audio_r, 1e-9);
}

void BM_DecodeBothChannelsInGrammar(benchmark::State& state) {
  decode_both(state, {"how high are the walls", "where is the rectors palace", "what happened in 1667", "can you repeat that"},
              {"who is saint blaise", "how long is stradun", "when was the sponza palace built", "thank you"});
}
BENCHMARK(BM_DecodeBothChannelsInGrammar)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_DecodeBothChannelsOutOfGrammar(benchmark::State& state) {
  // Rejected speech costs more: the closed part, then the bounded word loop, are both tried.
  decode_both(state, {"i would like a pizza with mushrooms", "please turn off the television"},
              {"my brother plays the guitar very badly", "is there a bus to the airport"});
}
BENCHMARK(BM_DecodeBothChannelsOutOfGrammar)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// Visitors' questions in their own words (corpus-style, not from it) in the script's Tour state.
void BM_DecodeBothChannelsDialogueState(benchmark::State& state) {
  decode_both(state, {"where can i get a ticket for the cable car", "how can i get up on the walls", "which saint protects the city", "thank you goodbye"},
              {"could you show me the way to the cathedral", "when does the franciscan monastery open", "is there a good restaurant near here", "what happened in the earthquake"},
              tour_state());
}
BENCHMARK(BM_DecodeBothChannelsDialogueState)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// Taking the Tour state's grammar (its language model and pronunciations) on a loaded recognizer, first
// time: what a decode waits for when the grammar is applied only when speech comes.
void BM_SetGrammarDialogueState(benchmark::State& state) {
  const RecognitionGrammar g = tour_state();
  for (auto _ : state) {
    state.PauseTiming();
    Recognizer r;
    r.set_grammar(tour());
    state.ResumeTiming();
    r.set_grammar(g);
  }
}
BENCHMARK(BM_SetGrammarDialogueState)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_EndpointerTwoChannels(benchmark::State& state) {
  Samples a = add_noise(pad(trim(speak("how high are the walls", {"en-us", 150, 50})), 1.0, 1.0), 30, 1);
  Samples b = add_noise(mix(Samples(a.size(), 0), a, -12, 0.002), 30, 2);
  for (auto _ : state) {
    Endpointer ep;
    ep.add_channel("left", "left");
    ep.add_channel("right", "right");
    for (std::size_t i = 0; i + 320 <= a.size(); i += 320) {
      const TimePoint t = TimePoint{} + Duration(static_cast<std::int64_t>(i) * 62500);
      benchmark::DoNotOptimize(ep.push(0, t, std::span<const std::int16_t>(a.data() + i, 320)));
      benchmark::DoNotOptimize(ep.push(1, t, std::span<const std::int16_t>(b.data() + i, 320)));
    }
    benchmark::DoNotOptimize(ep.flush());
  }
  state.counters["audio_s_per_s"] = benchmark::Counter(a.size() / 16000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EndpointerTwoChannels)->Unit(benchmark::kMillisecond);

// Five questions spoken into one microphone, delivered in real time as a device would; for each, the
// time from the end of speech (the endpointer's speech-end message) to the recognized or unrecognized
// message, minus the configured 0.5 s end silence that has to pass before anyone can know speech ended.
void latency_from_the_end_of_speech(benchmark::State& state, const RecognitionGrammar& g, const std::vector<std::string>& questions) {
  const Samples audio = questions_in_a_row(questions);
  std::vector<double> beyond;
  for (auto _ : state) {
    LocalBus bus;
    SystemClock clock;
    std::mutex mutex;
    std::vector<TimePoint> ends, results;
    SubscribeOptions inline_delivery;
    inline_delivery.delivery = Delivery::Inline;
    auto sub = bus.subscribe("input.speech.*", [&](const Message& m) {
      std::lock_guard lock(mutex);
      if (m.type == "input.speech.activity" && !m.get<SpeechActivity>()->speaking) ends.push_back(m.origin);
      if (m.type == "input.speech.recognized" || m.type == "input.speech.unrecognized") results.push_back(m.created);
    }, inline_delivery);
    AsrOptions options;
    options.recognizer = recognizer_options;
    options.endpoint.end_silence = 0.5;
    options.decode_ahead = state.range(0) != 0;  // /1: decoded during the end silence (the kiosk's default)
    AsrPipeline asr(bus, clock, options);
    asr.set_grammar(g);
    asr.add_microphone("left", "left");
    speak_into_microphone(bus, clock, audio, "left");
    asr.finish();
    std::lock_guard lock(mutex);
    if (results.size() != ends.size()) {
      state.SkipWithError("not one result per utterance");
      return;
    }
    std::sort(results.begin(), results.end());
    for (std::size_t i = 0; i < results.size(); ++i) beyond.push_back(to_seconds(results[i] - ends[i]) * 1000.0 - 500.0);
  }
  std::sort(beyond.begin(), beyond.end());
  if (beyond.empty()) return;
  state.counters["median_ms"] = beyond[beyond.size() / 2];
  state.counters["max_ms"] = beyond.back();
  state.counters["utterances"] = static_cast<double>(beyond.size());
}

void BM_LatencyFromTheEndOfSpeech(benchmark::State& state) {
  RecognitionGrammar g;
  g.name = "Tour";
  g.jsgf = "#JSGF V1.0;\ngrammar t;\npublic <s> = how high are the walls | where is the cathedral | yes | no | who is saint blaise;\n";
  latency_from_the_end_of_speech(state, g, {"yes", "how high are the walls", "no", "where is the cathedral", "who is saint blaise"});
}
BENCHMARK(BM_LatencyFromTheEndOfSpeech)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

// The same in the script's Tour state (language model searched on every utterance).
void BM_LatencyFromTheEndOfSpeechDialogueState(benchmark::State& state) {
  latency_from_the_end_of_speech(state, tour_state(),
                                 {"where can i get a ticket for the cable car", "how high are the walls", "which saint protects the city", "where is the cathedral", "thank you goodbye"});
}
BENCHMARK(BM_LatencyFromTheEndOfSpeechDialogueState)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::string(argv[i]) == "--asr-option" && i + 1 < argc) {
      try {
        set_recognizer_option(recognizer_options, argv[++i]);
      } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
      }
      continue;
    }
    rest.push_back(argv[i]);
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  if (benchmark::ReportUnrecognizedArguments(n, rest.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
