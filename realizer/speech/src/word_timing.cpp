// Word timing: token helpers, rate tables, measuring with espeak-ng, and the thesis Table 1 evaluation.
// The networks are in timing_features.cpp, timing_network.cpp, timing_training.cpp and thesis_networks.cpp.
#include "dubravka/realizer/speech/word_timing.hpp"

#include "dubravka/core/paths.hpp"
#include "timing_detail.hpp"

namespace dubravka::realizer::speech {
using namespace timing_detail;

std::string core_word(const std::string& token) {
  std::vector<std::uint32_t> cps = code_points(token);
  std::size_t a = 0, b = cps.size();
  while (a < b && !is_alnum_cp(cps[a])) ++a;
  while (b > a && !is_alnum_cp(cps[b - 1])) --b;
  std::string out;
  for (std::size_t i = a; i < b; ++i) {
    std::uint32_t c = lower_cp(cps[i]);
    if (c < 0x80) out += static_cast<char>(c);
    else if (c < 0x800) out += static_cast<char>(0xC0 | (c >> 6)), out += static_cast<char>(0x80 | (c & 0x3F));
    else if (c < 0x10000) out += static_cast<char>(0xE0 | (c >> 12)), out += static_cast<char>(0x80 | ((c >> 6) & 0x3F)), out += static_cast<char>(0x80 | (c & 0x3F));
    else out += static_cast<char>(0xF0 | (c >> 18)), out += static_cast<char>(0x80 | ((c >> 12) & 0x3F)), out += static_cast<char>(0x80 | ((c >> 6) & 0x3F)), out += static_cast<char>(0x80 | (c & 0x3F));
  }
  return out;
}

int punctuation_class(const std::string& token) {
  std::size_t b = token.size();
  int cls = 0;
  while (b > 0 && !std::isalnum(static_cast<unsigned char>(token[b - 1])) && static_cast<unsigned char>(token[b - 1]) < 0x80) {
    char c = token[b - 1];
    int k = (c == ',' || c == ';' || c == ':') ? 1 : c == '.' ? 2 : c == '?' ? 3 : c == '!' ? 4 : 5;
    if (k != 5 || cls == 0) cls = std::max(cls == 5 ? 0 : cls, k);
    --b;
  }
  return cls;
}

double RateTable::factor(int rate) const {
  if (points.empty()) return 1.0;
  if (rate <= points.front().first) return points.front().second * (points.front().first / static_cast<double>(std::max(rate, 1)));
  if (rate >= points.back().first) return points.back().second * (points.back().first / static_cast<double>(rate));
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (rate <= points[i].first) {
      auto [r0, f0] = points[i - 1];
      auto [r1, f1] = points[i];
      double u = (rate - r0) / static_cast<double>(r1 - r0);
      return f0 + u * (f1 - f0);
    }
  }
  return 1.0;
}

std::vector<double> DurationModel::starts(const std::vector<std::string>& words, int rate, double* end) const {
  std::vector<double> d = durations(words, rate);
  std::vector<double> s(d.size());
  double t = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    s[i] = t;
    t += d[i];
  }
  if (end) *end = t;
  return s;
}

std::vector<Utterance> measure_all(const std::vector<std::string>& sentences, const Voice& voice, const Progress& progress) {
  std::vector<Utterance> out;
  out.reserve(sentences.size());
  for (std::size_t i = 0; i < sentences.size(); ++i) {
    Utterance u = measure(sentences[i], voice);
    if (!u.words.empty() && u.end > 0) out.push_back(std::move(u));
    if (progress && (i % 64 == 0 || i + 1 == sentences.size())) progress(i + 1, sentences.size(), "measuring " + voice.name);
  }
  return out;
}

RateTable measure_rates(const std::vector<std::string>& sentences, const Voice& voice, const Progress& progress) {
  static constexpr int kRates[] = {80, 100, 125, 150, 175, 200, 250, 300, 350, 400, 450};
  RateTable table;
  table.points.clear();
  std::size_t n = std::min<std::size_t>(sentences.size(), 60);
  double reference = 0;
  std::vector<double> totals;
  std::size_t step = 0;
  for (int rate : kRates) {
    Voice v = voice;
    v.rate = rate;
    double total = 0;
    for (std::size_t i = 0; i < n; ++i) total += measure(sentences[i], v).end;
    totals.push_back(total);
    if (rate == TimingNetwork::kReferenceRate) reference = total;
    if (progress) progress(++step, std::size(kRates), "rates");
  }
  for (std::size_t i = 0; i < std::size(kRates); ++i)
    table.points.emplace_back(kRates[i], reference > 0 ? totals[i] / reference : 1.0);
  return table;
}

// ------------------------------------------------------------------------------------------------

namespace {

// The shares and extremes of a set of onset errors.
class ErrorTally {
 public:
  explicit ErrorTally(double interval) { ev_.interval = interval; }
  void add(double err) {
    ++ev_.handled;
    n80_ += err <= 0.080;
    n40_ += err <= 0.040;
    n10_ += err <= 0.010;
    sum_ += err;
    ev_.largest = std::max(ev_.largest, err);
    ev_.smallest = ev_.handled == 1 ? err : std::min(ev_.smallest, err);
  }
  TimingEval result() const {
    TimingEval ev = ev_;
    if (ev.handled) {
      double n = static_cast<double>(ev.handled);
      ev.within80 = n80_ / n, ev.within40 = n40_ / n, ev.within10 = n10_ / n, ev.mean = sum_ / n;
    }
    return ev;
  }

 private:
  TimingEval ev_;
  std::size_t n80_ = 0, n40_ = 0, n10_ = 0;
  double sum_ = 0;
};

}  // namespace

TimingEval evaluate(const DurationModel& model, const std::vector<Utterance>& data, double interval, int rate) {
  ErrorTally tally(interval);
  for (const Utterance& u : data) {
    // The sync word: the word whose actual onset is nearest the interval (within a quarter second).
    std::size_t best = 0;
    double best_gap = 1e9;
    for (std::size_t i = 1; i < u.starts.size(); ++i) {
      double gap = std::fabs(u.starts[i] - interval);
      if (gap < best_gap && core_word(u.words[i]) != "") best_gap = gap, best = i;
    }
    if (best == 0 || best_gap > 0.25) continue;
    std::vector<double> d = model.durations(u.words, rate);
    double predicted = 0;
    for (std::size_t i = 0; i < best; ++i) predicted += d[i];
    tally.add(std::fabs(predicted - u.starts[best]));
  }
  return tally.result();
}

TimingEval evaluate_whole(const DurationModel& model, const std::vector<Utterance>& data, int rate, std::vector<WordError>* worst,
                          std::size_t keep) {
  ErrorTally tally(0);
  std::vector<WordError> errors;
  for (std::size_t u = 0; u < data.size(); ++u) {
    const Utterance& utt = data[u];
    std::vector<double> predicted = model.starts(utt.words, rate);
    for (std::size_t i = 1; i < utt.words.size() && i < predicted.size(); ++i) {
      if (core_word(utt.words[i]).empty()) continue;
      tally.add(std::fabs(predicted[i] - utt.starts[i]));
      if (worst) errors.push_back({utt.words[i], u, i, utt.starts[i], predicted[i]});
    }
  }
  if (worst) {
    auto size = [](const WordError& e) { return std::fabs(e.predicted - e.actual); };
    std::size_t n = std::min(keep, errors.size());
    std::partial_sort(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(n), errors.end(),
                      [&](const WordError& x, const WordError& y) { return size(x) > size(y); });
    errors.resize(n);
    *worst = std::move(errors);
  }
  return tally.result();
}

std::filesystem::path timing_weights_path(const std::string& voice, bool thesis) {
  std::string name;
  for (char c : voice) name += (std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '_') ? c : '_';
  if (name.empty()) name = "default";
  return project_dir() / "assets" / "timing" / (name + (thesis ? ".thesis.net" : ".net"));
}

}  // namespace dubravka::realizer::speech
