#pragma once
// What `dubravka speech`'s subcommands share (command_speech.cpp: say, voices and the command line;
// command_speech_train.cpp: train-timing; command_speech_eval.cpp: eval-timing).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "dubravka/realizer/speech/word_timing.hpp"

namespace dubravka::app::speech_cli {

using namespace dubravka::realizer::speech;

// One line on stderr, redrawn: [#####.....] 42% what
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled) {}
  ~ProgressBar() { finish(); }
  void operator()(std::size_t done, std::size_t total, const std::string& what) {
    if (!enabled_ || total == 0) return;
    int pct = static_cast<int>(100.0 * static_cast<double>(done) / static_cast<double>(total));
    if (pct == last_pct_ && what == last_what_) return;
    if (what != last_what_ && !last_what_.empty()) std::fputc('\n', stderr);
    last_pct_ = pct, last_what_ = what;
    int filled = pct * 30 / 100;
    std::fprintf(stderr, "\r[%s%s] %3d%% %s", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(30 - filled), '.').c_str(), pct, what.c_str());
    std::fflush(stderr);
    open_ = true;
  }
  void finish() {
    if (open_) std::fputc('\n', stderr);
    open_ = false;
    last_what_.clear();
    last_pct_ = -1;
  }

 private:
  bool enabled_;
  bool open_ = false;
  int last_pct_ = -1;
  std::string last_what_;
};

inline std::string default_voice(const std::string& lang) { return lang == "hr" ? "hr" : "en+f3"; }

struct SpeechTrainArgs {
  std::vector<std::string> languages{"en", "hr"};
  std::string out_dir;
  std::size_t max_sentences = 20000;
  int epochs = 20;
  int thesis_epochs = 40;
  int hidden1 = 96, hidden2 = TrainOptions{}.hidden2;  // the committed en+f3 weights (issue 21)
  std::size_t max_utterances = 8000;
  double onset_weight = TrainOptions{}.onset_weight;
  std::string cache_dir;
  std::string script;
  bool quiet = false;
  bool validate = false;  // 1 in 10 joined utterances (and their sentences) left out, measured, nothing written
  int version = TrainOptions{}.version;
  bool final_identity = true;  // --no-final-identity: TrainOptions::identity_on_final (v8 weights)
  bool ours_only = false;  // --ours-only: the thesis baseline is neither trained nor written
  int members = TrainOptions{}.members;  // --members: networks averaged (v8 weights when more than one)
  std::uint32_t seed = TrainOptions{}.seed;  // of our network's initial weights and batch order
  bool measure_only = false;  // measure into --cache (the joined utterances first) and train nothing
  std::string words_out;  // --validate: every validation word (phonemes, durations, onsets) to this TSV
};

struct SpeechEvalArgs {
  std::vector<std::string> languages{"en", "hr"};
  std::string weights_dir;
  std::size_t max_sentences = 4000;
  std::size_t max_utterances = 600;
  std::string cache_dir;
  std::string script;
  std::size_t worst = 0;
  std::string words_out;
  bool json = false;
  bool measure_only = false;  // measure into --cache, evaluate nothing
};

// <dir>/<voice>.<part>.tsv, or nothing when no cache folder was given.
inline std::filesystem::path cache_file(const std::string& dir, const std::string& voice, const char* part) {
  if (dir.empty()) return {};
  return std::filesystem::path(dir) / (timing_weights_path(voice).stem().string() + "." + part + ".tsv");
}

// `v` cut to `n` items, evenly spread over it.
std::vector<std::string> capped(const std::vector<std::string>& v, std::size_t n);
// The tour's multi-sentence utterances (scripts/dubrovnik.aiml unless `script` names another).
std::vector<std::string> tour_utterances(const std::string& script);

int run_train(const SpeechTrainArgs& a);
int run_eval(const SpeechEvalArgs& a);

}  // namespace dubravka::app::speech_cli
