#pragma once
// The recognizer's helpers that need no pocketsphinx header: the senone score folder, CPU time,
// filler words, the speech a search left to fillers, dither.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "hesitation_fillers.hpp"

namespace dubravka::asr::detail {

// Removes the score folders of recognizers whose process is gone (their names carry the process id).
void remove_stale_score_dirs(const std::filesystem::path& dir);
// A private folder for the phone loop's senone scores (throws ModelError when none can be made).
std::filesystem::path make_score_dir();
double thread_cpu_seconds();
// pocketsphinx's silence and noise words ("<sil>", "[NOISE]", "+SPN+"...), and the hesitations
// ("um": hesitation_fillers.hpp), which are heard as nothing.
bool is_filler(const std::string& w);
// "word(2)" -> "word".
std::string base_word(std::string w);
// The value that a `fraction` of `values` reach or exceed.
double nth_loudest(std::vector<double> values, double fraction);
double logistic(double x);
// One least significant bit of fixed-seed triangular noise (see recognizer.cpp).
std::vector<std::int16_t> dithered(std::span<const std::int16_t> samples, double noise_floor = 0);

struct Segment {
  std::string word;
  int start = 0, end = 0;  // frames, inclusive
  double ascr = 0;
};

// Sounding frames inside fillers reached from a word's edge without crossing a pause (kMaxGap
// quiet frames in a row).
template <class Sounding>
int speech_attached_to_words(const std::vector<Segment>& segs, Sounding sounding) {
  constexpr int kMaxGap = 8;
  if (segs.empty()) return 0;
  const int n = segs.back().end + 1;
  std::vector<char> word(static_cast<std::size_t>(std::max(n, 0)), 0);
  for (auto& s : segs)
    if (!is_filler(s.word) || is_hesitation(base_word(s.word)))  // a hesitation was heard, not left out
      for (int f = std::max(s.start, 0); f <= s.end && f < n; ++f) word[static_cast<std::size_t>(f)] = 1;
  std::vector<char> counted(word.size(), 0);
  int total = 0;
  auto walk = [&](int from, int step) {
    for (int f = from, quiet = 0; f >= 0 && f < n && !word[static_cast<std::size_t>(f)] && quiet < kMaxGap; f += step) {
      if (!sounding(f)) {
        ++quiet;
        continue;
      }
      quiet = 0;
      if (!counted[static_cast<std::size_t>(f)]) total += counted[static_cast<std::size_t>(f)] = 1;
    }
  };
  for (int f = 0; f < n; ++f) {
    if (!word[static_cast<std::size_t>(f)]) continue;
    if (f > 0 && !word[static_cast<std::size_t>(f - 1)]) walk(f - 1, -1);
    if (f + 1 < n && !word[static_cast<std::size_t>(f + 1)]) walk(f + 1, +1);
  }
  return total;
}

}  // namespace dubravka::asr::detail
