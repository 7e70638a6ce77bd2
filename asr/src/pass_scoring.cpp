#include "pass_scoring.hpp"

#include <algorithm>

namespace dubravka::asr::detail {

PassScore score_pass(const std::vector<Segment>& segs, const std::vector<double>& phone_frame,
                     const std::function<bool(int)>& sounding) {
  PassScore out;
  auto& words = out.words;
  for (auto& s : segs)
    if (!is_filler(s.word)) words.push_back(&s);
  if (words.empty()) return out;
  auto phone_sum = [&](int a, int b) {
    double t = 0;
    for (int f = a; f <= b; ++f)
      if (f >= 0 && static_cast<std::size_t>(f) < phone_frame.size()) t += phone_frame[static_cast<std::size_t>(f)];
    return t;
  };
  const int span_a = words.front()->start, span_b = words.back()->end;
  double gram = 0;
  double worst = 0;
  std::vector<double> word_llr;
  for (auto& s : segs) {
    const int len = s.end - s.start + 1;
    const double llr = (phone_sum(s.start, s.end) - s.ascr) / len;
    if (s.end >= span_a && s.start <= span_b) gram += s.ascr;
    if (!is_filler(s.word)) {
      word_llr.push_back(llr);
      worst = std::max(worst, llr);
    } else if (len >= 15 && s.start > span_a && s.end < span_b) {
      // Silence laid over speech between words. Not at the edges: there the lead-in and tail are
      // background noise, which the phone loop fits as fricatives better than the silence model
      // does; speech left to fillers there counts in the whole-utterance test.
      worst = std::max(worst, llr);
    }
  }
  // Frames of the span: fillers inside it count too (from their first to the last word's end).
  int first = span_b, last = span_a;
  for (auto& s : segs)
    if (s.end >= span_a && s.start <= span_b) {
      first = std::min(first, s.start);
      last = std::max(last, s.end);
    }
  const double utt_llr = (phone_sum(first, last) - gram) / std::max(1, last - first + 1);
  // The same over the whole utterance: speech the grammar left to fillers outside its words
  // ("bye" and a sentence of noise around it) counts against it too.
  double all = 0;
  int all_first = segs.front().start, all_last = segs.front().end;
  for (auto& s : segs) {
    all += s.ascr;
    all_first = std::min(all_first, s.start);
    all_last = std::max(all_last, s.end);
  }
  const double whole_llr = (phone_sum(all_first, all_last) - all) / std::max(1, all_last - all_first + 1);
  for (auto* w : words) out.text += (out.text.empty() ? "" : " ") + base_word(w->word);
  // Speech the search left to its fillers although it runs on from a word: a long sentence heard
  // as "bye" with the rest given to noise. Sounds set apart from the words by a pause (a
  // hesitation, a cough) do not count; the likelihood tests above judge them.
  out.speech_left_out = speech_attached_to_words(segs, sounding) * 0.01;
  out.word_llr = std::move(word_llr);
  out.utterance_llr = utt_llr;
  out.worst_word_llr = worst;
  out.whole_llr = whole_llr;
  return out;
}

}  // namespace dubravka::asr::detail
