// Time to first audio (espeak-ng, 25-word sentence) and word-timing inference per word.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "dubravka/realizer/speech/tts.hpp"
#include "dubravka/realizer/speech/word_timing.hpp"

namespace {
using namespace dubravka::realizer::speech;

const char* kSentence =
    "Welcome to Dubrovnik, the pearl of the Adriatic, where the old walls have guarded the city and its people "
    "for more than seven hundred years.";  // 25 words

void BM_TimeToFirstAudio(benchmark::State& state) {
  Tts& tts = Tts::instance();
  tts.say("warm up");
  for (auto _ : state) {
    // Stop at the first block: what a player waits for before sound can start.
    Synthesis s = tts.say(kSentence, {}, [](const std::int16_t*, std::size_t) { return false; });
    benchmark::DoNotOptimize(s.samples.data());
  }
}
BENCHMARK(BM_TimeToFirstAudio)->Unit(benchmark::kMillisecond);

void BM_WholeSentence(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(Tts::instance().say(kSentence).samples.size());
}
BENCHMARK(BM_WholeSentence)->Unit(benchmark::kMillisecond);

// The committed network (or the weights file DUBRAVKA_BENCH_WEIGHTS names, to price a candidate before
// it is committed) and the bench sentence's tokens.
bool load_network(TimingNetwork& net, std::vector<std::string>& words, benchmark::State& state) {
  std::string error;
  const char* other = std::getenv("DUBRAVKA_BENCH_WEIGHTS");
  if (!net.load(other && *other ? std::filesystem::path(other) : timing_weights_path("en+f3"), &error)) {
    state.SkipWithError(error.c_str());
    return false;
  }
  std::string s = kSentence;
  for (std::size_t from = 0; from < s.size();) {
    std::size_t sp = s.find(' ', from);
    words.push_back(s.substr(from, sp - from));
    if (sp == std::string::npos) break;
    from = sp + 1;
  }
  return true;
}

// The prediction step alone (features and network for every word; the phonemes found beforehand, once
// per utterance text): what the 5 us per word budget is for.
void BM_NetworkPerWord(benchmark::State& state) {
  TimingNetwork net;
  std::vector<std::string> words;
  if (!load_network(net, words, state)) return;
  const std::vector<std::string> phonemes = net.phonemize(words);
  for (auto _ : state) benchmark::DoNotOptimize(net.predict(words, phonemes, 175));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * words.size()));
}
BENCHMARK(BM_NetworkPerWord)->Unit(benchmark::kMicrosecond);

// espeak-ng's text-to-phoneme for every word (through the shared engine), once per utterance text.
void BM_PhonemizePerWord(benchmark::State& state) {
  TimingNetwork net;
  std::vector<std::string> words;
  if (!load_network(net, words, state)) return;
  for (auto _ : state) benchmark::DoNotOptimize(net.phonemize(words));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * words.size()));
}
BENCHMARK(BM_PhonemizePerWord)->Unit(benchmark::kMicrosecond);

// Both: what a planner pays for an utterance it has not seen (durations()).
void BM_DurationsPerWord(benchmark::State& state) {
  TimingNetwork net;
  std::vector<std::string> words;
  if (!load_network(net, words, state)) return;
  for (auto _ : state) benchmark::DoNotOptimize(net.durations(words, 175));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * words.size()));
}
BENCHMARK(BM_DurationsPerWord)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
