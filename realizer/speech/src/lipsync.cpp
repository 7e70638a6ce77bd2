#include "dubravka/realizer/speech/lipsync.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "dubravka/core/face_channels.hpp"

namespace dubravka::realizer::speech {

float MouthFrame::weight(std::string_view channel) const {
  for (std::size_t i = 0; i < face::kVisemes.size(); ++i)
    if (face::kVisemes[i] == channel) return visemes[i];
  return 0;
}

int MouthFrame::dominant() const {
  return static_cast<int>(std::max_element(visemes.begin(), visemes.end()) - visemes.begin());
}

namespace {
int vowel_viseme(char c) {
  switch (c) {
    case 'a': case 'A': case 'V': return kaa;
    case 'e': case 'E': case '3': case '@': return kE;
    case 'i': case 'I': case 'y': case 'Y': return kI;
    case 'o': case 'O': case '0': return kO;
    case 'u': case 'U': case 'w': return kU;
    default: return -1;
  }
}
}  // namespace

VisemePair viseme_of_espeak(std::string_view p) {
  if (p.empty() || p[0] == '_' || p[0] == '?' || p[0] == '#') return {kSil, -1, 1};
  if (p.rfind("tS", 0) == 0 || p.rfind("dZ", 0) == 0 || p[0] == 'S' || p[0] == 'Z' || p[0] == 'c' || p[0] == 'J') return {kCH, -1, 1};
  switch (p[0]) {
    case 'p': case 'b': case 'm': return {kPP, -1, 1};
    case 'f': case 'v': return {kFF, -1, 1};
    case 'T': case 'D': return {kTH, -1, 1};
    case 't': case 'd': return {kDD, -1, 1};
    case 'k': case 'g': case 'N': case 'x': case 'q': case 'G': return {kkk, -1, 1};
    case 's': case 'z': return {kSS, -1, 1};
    case 'n': case 'l': case 'L': return {knn, -1, 1};
    case 'r': case 'R': return {kRR, -1, 1};
    case 'w': return {kU, -1, 1};
    case 'j': return {kI, -1, 0.7f};
    case 'h': return {kE, -1, 0.4f};
    default: break;
  }
  int first = vowel_viseme(p[0]);
  if (first < 0) return {kSil, -1, 1};
  float strength = p[0] == '@' || p[0] == '3' ? 0.7f : 1.0f;
  // Diphthongs: aI aU eI oU OI i@ e@ U@ ... (a second vowel letter after the first).
  for (std::size_t k = 1; k < p.size(); ++k) {
    if (p[k] == ':' || p[k] == '#' || std::isdigit(static_cast<unsigned char>(p[k]))) continue;
    int second = vowel_viseme(p[k]);
    if (second >= 0 && second != first) return {first, second, strength};
    break;
  }
  return {first, -1, strength};
}

VisemePair viseme_of_arpabet(std::string_view p) {
  std::string s;
  for (char c : p) if (std::isalpha(static_cast<unsigned char>(c))) s += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (s.empty() || s == "SIL" || s[0] == '+' || s == "NSN" || s == "SPN") return {kSil, -1, 1};
  static const std::pair<const char*, VisemePair> table[] = {
      {"P", {kPP}}, {"B", {kPP}}, {"M", {kPP}}, {"F", {kFF}}, {"V", {kFF}}, {"TH", {kTH}}, {"DH", {kTH}},
      {"T", {kDD}}, {"D", {kDD}}, {"K", {kkk}}, {"G", {kkk}}, {"NG", {kkk}}, {"CH", {kCH}}, {"JH", {kCH}},
      {"SH", {kCH}}, {"ZH", {kCH}}, {"S", {kSS}}, {"Z", {kSS}}, {"N", {knn}}, {"L", {knn}}, {"R", {kRR}},
      {"ER", {kRR}}, {"W", {kU}}, {"Y", {kI, -1, 0.7f}}, {"HH", {kE, -1, 0.4f}}, {"AA", {kaa}}, {"AE", {kaa}},
      {"AH", {kaa, -1, 0.8f}}, {"AO", {kO}}, {"AW", {kaa, kU}}, {"AY", {kaa, kI}}, {"EH", {kE}}, {"EY", {kE, kI}},
      {"IH", {kI}}, {"IY", {kI}}, {"OW", {kO, kU}}, {"OY", {kO, kI}}, {"UH", {kU}}, {"UW", {kU}},
  };
  for (const auto& [name, v] : table)
    if (s == name) return v;
  return {kSil, -1, 1};
}

void LipSync::add(int viseme, double start, double end, float weight) {
  if (end <= start) return;
  if (viseme != kPP && end - start < kShort) weight *= static_cast<float>((end - start) / kShort);
  if (!targets_.empty() && targets_.back().viseme == viseme && std::fabs(targets_.back().end - start) < 1e-6) {
    targets_.back().end = end;  // same shape continues: one target, no re-opening
    targets_.back().weight = std::max(targets_.back().weight, weight);
    return;
  }
  targets_.push_back({viseme, start, end, weight});
}

void LipSync::loudness(const std::vector<std::int16_t>& samples, int sample_rate) {
  envelope_.clear();
  if (sample_rate <= 0 || samples.empty()) return;
  const std::size_t frame = static_cast<std::size_t>(sample_rate / 100);
  std::vector<float> rms;
  for (std::size_t i = 0; i < samples.size(); i += frame) {
    double sum = 0;
    std::size_t n = std::min(frame, samples.size() - i);
    for (std::size_t k = 0; k < n; ++k) sum += static_cast<double>(samples[i + k]) * samples[i + k];
    rms.push_back(static_cast<float>(std::sqrt(sum / static_cast<double>(std::max<std::size_t>(n, 1)))));
  }
  std::vector<float> sorted = rms;
  std::sort(sorted.begin(), sorted.end());
  float ref = std::max(sorted[sorted.size() * 95 / 100], 300.0f);
  float level = 0;
  for (float r : rms) {
    float x = std::min(1.0f, r / ref);
    level += (x > level ? 0.6f : 0.15f) * (x - level);  // attack ~15 ms, release ~60 ms
    envelope_.push_back(std::pow(level, 0.7f));
  }
}

// A phone's viseme, or a diphthong's two visemes one after the other (each half the phone).
void LipSync::add_phone(const VisemePair& v, double start, double end) {
  if (v.first == kSil) return;
  if (v.second >= 0) {
    double mid = 0.5 * (start + end);
    add(v.first, start, mid, v.strength);
    add(v.second, mid, end, v.strength);
  } else {
    add(v.first, start, end, v.strength);
  }
}

LipSync LipSync::from_synthesis(const Synthesis& s) {
  LipSync l;
  l.duration_ = s.duration();
  for (const SynthPhoneme& p : s.phonemes) {
    l.add_phone(viseme_of_espeak(p.name), p.start, p.end);
  }
  l.loudness(s.samples, s.sample_rate);
  return l;
}

LipSync LipSync::from_phones(const std::vector<TimedPhone>& phones, const std::vector<std::int16_t>& samples, int sample_rate) {
  LipSync l;
  l.duration_ = sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0;
  for (const TimedPhone& p : phones) {
    l.duration_ = std::max(l.duration_, p.end);
    l.add_phone(viseme_of_arpabet(p.name), p.start, p.end);
  }
  l.loudness(samples, sample_rate);
  return l;
}

MouthFrame LipSync::at(double t) const {
  MouthFrame f;
  float pp = 0;
  // Targets are in time order; only those within kBlend of t matter.
  auto first = std::lower_bound(targets_.begin(), targets_.end(), t - 2 * kBlend - 1.0,
                                [](const VisemeTarget& v, double x) { return v.start < x; });
  for (auto it = first; it != targets_.end() && it->start <= t + kBlend; ++it) {
    if (it->end + kBlend < t) continue;
    double e;
    if (t >= it->start && t <= it->end) e = 1;
    else {
      double d = t < it->start ? it->start - t : t - it->end;
      e = 0.5 * (1 + std::cos(3.14159265358979 * d / kBlend));
    }
    float w = static_cast<float>(e) * it->weight;
    auto idx = static_cast<std::size_t>(it->viseme);
    f.visemes[idx] = std::max(f.visemes[idx], w);
    if (it->viseme == kPP && t >= it->start && t <= it->end) pp = 1;
  }
  if (pp > 0) {
    for (std::size_t i = 0; i < f.visemes.size(); ++i)
      if (i != static_cast<std::size_t>(kPP)) f.visemes[i] = 0;
    f.visemes[kPP] = 1;
  } else {
    pp = f.visemes[kPP];
  }
  float sum = 0;
  for (std::size_t i = 1; i < f.visemes.size(); ++i) sum += f.visemes[i];
  if (sum > 1) {
    for (std::size_t i = 1; i < f.visemes.size(); ++i) f.visemes[i] /= sum;
    sum = 1;
  }
  f.visemes[kSil] = 1 - sum;
  if (!envelope_.empty() && t >= 0) {
    double x = t * 100;
    auto i = static_cast<std::size_t>(x);
    float a = i < envelope_.size() ? envelope_[i] : 0, b = i + 1 < envelope_.size() ? envelope_[i + 1] : 0;
    float u = static_cast<float>(x - static_cast<double>(i));
    f.jaw = (a + u * (b - a)) * (1 - pp) * (1 - f.visemes[kSil] * 0.5f);
  }
  return f;
}

}  // namespace dubravka::realizer::speech
