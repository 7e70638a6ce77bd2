#include "dubravka/realizer/speech/word_timing.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>
#include <random>

#include "dubravka/core/paths.hpp"
#include "utf8.hpp"

namespace dubravka::realizer::speech {
namespace {

// Code points of a UTF-8 string (stray bytes as themselves).
std::vector<std::uint32_t> code_points(std::string_view s) {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < s.size();) {
    unsigned char c = static_cast<unsigned char>(s[i]);
    std::size_t len = std::min(utf8_char_length(c), s.size() - i);
    std::uint32_t cp = len == 1 ? c : c & (0xFF >> (len + 1));
    for (std::size_t k = 1; k < len; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    out.push_back(cp);
    i += len;
  }
  return out;
}

std::uint32_t lower_cp(std::uint32_t c) {
  if (c < 128) return static_cast<std::uint32_t>(std::tolower(static_cast<int>(c)));
  if (c >= 0xC0 && c <= 0xDE && c != 0xD7) return c + 32;            // Latin-1
  if (c >= 0x100 && c <= 0x17F && (c % 2 == 0) && c != 0x138) return c + 1;  // Latin Extended-A (č ć š ž đ)
  return c;
}

bool is_alnum_cp(std::uint32_t c) { return c >= 128 || std::isalnum(static_cast<int>(c)); }
bool is_vowel_cp(std::uint32_t c) {
  c = lower_cp(c);
  return c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u' || c == 'y';
}

std::uint32_t hash_ngram(const std::uint32_t* p, int n, std::uint32_t salt) {
  std::uint32_t h = 2166136261u ^ salt;
  for (int k = 0; k < n; ++k) h = (h ^ p[k]) * 16777619u;
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  return h;
}

// --- weights file: magic, then fields; tensors as int16 with one float scale each ---
struct Writer {
  std::ofstream out;
  void u32(std::uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); }
  void f32(float v) { out.write(reinterpret_cast<const char*>(&v), 4); }
  void str(const std::string& s) { u32(static_cast<std::uint32_t>(s.size())); out.write(s.data(), static_cast<std::streamsize>(s.size())); }
  void tensor(const std::vector<float>& t) {
    float m = 0;
    for (float v : t) m = std::max(m, std::fabs(v));
    float scale = m > 0 ? m / 32767.0f : 1.0f;
    u32(static_cast<std::uint32_t>(t.size()));
    f32(scale);
    for (float v : t) {
      auto q = static_cast<std::int16_t>(std::lround(v / scale));
      out.write(reinterpret_cast<const char*>(&q), 2);
    }
  }
  void rates(const RateTable& r) {
    u32(static_cast<std::uint32_t>(r.points.size()));
    for (auto [rate, f] : r.points) u32(static_cast<std::uint32_t>(rate)), f32(static_cast<float>(f));
  }
};

struct Reader {
  std::ifstream in;
  bool ok = true;
  std::uint32_t u32() { std::uint32_t v = 0; in.read(reinterpret_cast<char*>(&v), 4); ok = ok && in.good(); return v; }
  float f32() { float v = 0; in.read(reinterpret_cast<char*>(&v), 4); ok = ok && in.good(); return v; }
  std::string str() {
    std::uint32_t n = u32();
    if (!ok || n > 4096) { ok = false; return {}; }
    std::string s(n, '\0');
    in.read(s.data(), n);
    ok = ok && in.good();
    return s;
  }
  std::vector<float> tensor(std::size_t expected) {
    std::uint32_t n = u32();
    float scale = f32();
    if (!ok || n != expected || !std::isfinite(scale)) { ok = false; return {}; }
    std::vector<std::int16_t> q(n);
    in.read(reinterpret_cast<char*>(q.data()), static_cast<std::streamsize>(2 * n));
    ok = ok && in.good();
    std::vector<float> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i] = q[i] * scale;
    return t;
  }
  RateTable rates() {
    RateTable r;
    std::uint32_t n = u32();
    if (!ok || n > 64) { ok = false; return r; }
    r.points.clear();
    for (std::uint32_t i = 0; i < n; ++i) {
      int rate = static_cast<int>(u32());
      r.points.emplace_back(rate, f32());
    }

    return r;
  }
};

constexpr char kMagicOurs[8] = {'D', 'B', 'V', 'T', 'N', 'E', 'T', '2'};  // 2: 16384 buckets, 40 dense features
constexpr char kMagicThesis[8] = {'D', 'B', 'V', 'T', 'H', 'S', 'S', '1'};

bool open_writer(Writer& w, const std::filesystem::path& file, const char (&magic)[8], std::string* error) {
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  w.out.open(file, std::ios::binary | std::ios::trunc);
  if (!w.out) {
    if (error) *error = "cannot write " + file.string();
    return false;
  }
  w.out.write(magic, 8);
  return true;
}

bool open_reader(Reader& r, const std::filesystem::path& file, const char (&magic)[8], std::string* error) {
  r.in.open(file, std::ios::binary);
  if (!r.in) {
    if (error) *error = "cannot read " + file.string();
    return false;
  }
  char m[8] = {};
  r.in.read(m, 8);
  if (r.in && std::memcmp(m, magic, 7) == 0 && m[7] != magic[7]) {
    if (error) *error = file.string() + ": weights of another network layout (version " + m[7] + ", expected " + magic[7] + "); run 'dubravka speech train-timing'";
    return false;
  }
  if (!r.in || std::memcmp(m, magic, 8) != 0) {
    if (error) *error = file.string() + " is not a word-timing weights file";
    return false;
  }
  return true;
}

float relu(float x) { return x > 0 ? x : 0; }
float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }

// Adam over a flat parameter vector; a step may touch only some entries (the sparse embedding rows).
// The bias corrections depend on the step number only, so they are computed once per step.
struct AdamStep {
  float lr = 0, c1 = 1, c2 = 1;  // c1 = 1 / (1 - b1^t), c2 = 1 / (1 - b2^t)
  AdamStep(float rate, int t)
      : lr(rate), c1(1.0f / (1.0f - std::pow(0.9f, static_cast<float>(t)))), c2(1.0f / (1.0f - std::pow(0.999f, static_cast<float>(t)))) {}
};
struct Adam {
  std::vector<float> m, v;
  void init(std::size_t n) { m.assign(n, 0), v.assign(n, 0); }
  void step(float* p, float* g, std::size_t i, const AdamStep& s) {
    m[i] = 0.9f * m[i] + 0.1f * g[i];
    v[i] = 0.999f * v[i] + 0.001f * g[i] * g[i];
    p[i] -= s.lr * m[i] * s.c1 / (std::sqrt(v[i] * s.c2) + 1e-8f);
    g[i] = 0;
  }
  void step_all(std::vector<float>& p, std::vector<float>& g, const AdamStep& s) {
    for (std::size_t i = 0; i < p.size(); ++i) step(p.data(), g.data(), i, s);
  }
};

// Derivative of the Huber loss (quadratic up to `delta`, linear beyond).
float huber_slope(float e, float delta) { return 2 * std::clamp(e, -delta, delta); }

constexpr float kOutScale = 10.0f;  // the network works in tenths of a second

}  // namespace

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

Utterance measure(const std::string& sentence, const Voice& voice) {
  Synthesis s = Tts::instance().say(sentence, voice);
  Utterance u;
  for (const SynthWord& w : s.words) {
    u.words.push_back(w.text);
    u.starts.push_back(w.start);
  }
  u.end = s.duration();
  return u;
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
// TimingNetwork

TimingNetwork::Sentence::Sentence(const std::vector<std::string>& w) : words(w) {
  letters.reserve(w.size());
  punct.reserve(w.size());
  for (const std::string& token : w) letters.push_back(code_points(core_word(token))), punct.push_back(punctuation_class(token));
}

TimingNetwork::Features TimingNetwork::features(const Sentence& sentence, std::size_t i) {
  Features f;
  const std::vector<std::string>& words = sentence.words;
  const std::string& token = words[i];
  const std::size_t n = words.size();
  static const std::vector<std::uint32_t> kNone;
  auto letters = [&](std::size_t k) -> const std::vector<std::uint32_t>& { return k < n ? sentence.letters[k] : kNone; };
  auto punctuation = [&](std::size_t k) { return sentence.punct[k]; };
  const std::vector<std::uint32_t>& cps = letters(i);
  const std::vector<std::uint32_t>& prev = i > 0 ? letters(i - 1) : kNone;
  const std::vector<std::uint32_t>& next = letters(i + 1);
  std::vector<std::uint32_t> framed;
  framed.reserve(cps.size() + 2);
  framed.push_back('^');
  framed.insert(framed.end(), cps.begin(), cps.end());
  framed.push_back('$');
  auto add = [&](std::uint32_t h) {
    if (f.n_sparse < static_cast<int>(f.sparse.size())) f.sparse[static_cast<std::size_t>(f.n_sparse++)] = static_cast<std::uint16_t>(h % kBuckets);
  };
  const int punct = punctuation(i);
  if (!cps.empty()) {
    add(hash_ngram(cps.data(), static_cast<int>(cps.size()), 0x5157u));  // the whole word
    // The neighbours as words: stress, reduction and linking depend on them.
    if (!next.empty()) add(hash_ngram(next.data(), static_cast<int>(next.size()), 0x4e58u));
    if (!prev.empty()) add(hash_ngram(prev.data(), static_cast<int>(prev.size()), 0x5052u));
    const std::vector<std::uint32_t>& after = punct == 0 ? letters(i + 2) : kNone;
    if (!after.empty()) add(hash_ngram(after.data(), static_cast<int>(after.size()), 0x4e32u));  // the word after next
    // The next word's first letters: the final consonant moves into a vowel-initial word ("town_is").
    if (!next.empty() && punct == 0) add(hash_ngram(next.data(), std::min<int>(2, static_cast<int>(next.size())), 0x4649u));
    std::uint32_t wp = static_cast<std::uint32_t>(punct) + 0x7000u;
    add(hash_ngram(cps.data(), static_cast<int>(cps.size()), wp));  // the word before its punctuation
    for (int g = 4; g >= 1; --g)
      for (std::size_t k = 0; k + static_cast<std::size_t>(g) <= framed.size(); ++k)
        if (g > 1 || (k > 0 && k + 1 < framed.size())) add(hash_ngram(framed.data() + k, g, static_cast<std::uint32_t>(g)));
  }
  const int len = static_cast<int>(cps.size());
  int groups = 0, digits = 0, upper = 0, tail = 0;
  bool in_group = false;
  for (std::uint32_t c : cps) {
    bool v = is_vowel_cp(c);
    if (v && !in_group) ++groups;
    in_group = v;
    tail = v ? 0 : tail + 1;
    if (c < 128 && std::isdigit(static_cast<int>(c))) ++digits;
  }
  for (std::uint32_t c : code_points(token))
    if (c < 128 && std::isupper(static_cast<int>(c))) ++upper;
  // The clause around the word: from after the previous punctuation to the next punctuated word.
  std::size_t until = 0, clause_end = n - 1;
  for (std::size_t k = i; k < n; ++k, ++until)
    if (punctuation(k) != 0) { clause_end = k; break; }
  std::size_t clause_start = i;
  while (clause_start > 0 && punctuation(clause_start - 1) == 0) --clause_start;
  int clauses = 0;
  for (std::size_t k = 0; k < i; ++k) clauses += punctuation(k) != 0;
  const int terminator = punctuation(clause_end);
  auto& d = f.dense;
  d[0] = len / 10.0f;
  d[1] = d[0] * d[0];
  d[2] = groups / 5.0f;
  d[3] = digits / 4.0f;
  d[4] = digits > 0;
  d[5] = len > 1 && upper == len;
  d[6] = upper > 0;
  d[static_cast<std::size_t>(7 + punct)] = 1;
  d[13] = i == 0;
  d[14] = i + 1 == n;
  d[15] = static_cast<float>(i) / 20.0f;
  d[16] = static_cast<float>(n - 1 - i) / 20.0f;
  d[17] = i > 0 && punctuation(i - 1) != 0;
  d[18] = next.size() / 10.0f;
  d[19] = !next.empty() && is_vowel_cp(next[0]);
  d[20] = std::min<std::size_t>(until, 8) / 8.0f;
  d[21] = token.find('\'') != std::string::npos;
  d[22] = token.find('-') != std::string::npos;
  d[23] = prev.size() / 10.0f;
  d[24] = digits * digits / 16.0f;
  d[25] = tail / 4.0f;
  d[26] = len <= 3;
  d[27] = std::min(clauses, 5) / 5.0f;
  d[static_cast<std::size_t>(28 + terminator)] = 1;  // how the clause ends (its intonation)
  d[34] = static_cast<float>(std::min<std::size_t>(clause_end - clause_start + 1, 24)) / 12.0f;
  d[35] = static_cast<float>(std::min<std::size_t>(i - clause_start, 24)) / 12.0f;
  d[36] = until == 1;  // the clause's last word comes next: where its last stress tends to fall
  d[37] = !prev.empty() && is_vowel_cp(prev.back());
  d[38] = !cps.empty() && is_vowel_cp(cps.front());
  d[39] = clause_start == 0 && clause_end + 1 == n;  // a sentence of one clause
  return f;
}

float TimingNetwork::forward(const Features& f, std::vector<float>* a1, std::vector<float>* a2) const {
  float h1[256];
  float h2[256];
  for (int j = 0; j < h1_; ++j) h1[j] = b1_[static_cast<std::size_t>(j)];
  for (int s = 0; s < f.n_sparse; ++s) {
    const float* row = &embed_[static_cast<std::size_t>(f.sparse[static_cast<std::size_t>(s)]) * static_cast<std::size_t>(h1_)];
    for (int j = 0; j < h1_; ++j) h1[j] += row[j];
  }
  for (int k = 0; k < kDense; ++k) {
    float x = f.dense[static_cast<std::size_t>(k)];
    if (x == 0) continue;
    const float* row = &dense_[static_cast<std::size_t>(k * h1_)];
    for (int j = 0; j < h1_; ++j) h1[j] += x * row[j];
  }
  for (int j = 0; j < h1_; ++j) h1[j] = relu(h1[j]);
  for (int j = 0; j < h2_; ++j) h2[j] = b2_[static_cast<std::size_t>(j)];
  for (int k = 0; k < h1_; ++k) {
    if (h1[k] == 0) continue;
    const float* row = &w2_[static_cast<std::size_t>(k * h2_)];
    for (int j = 0; j < h2_; ++j) h2[j] += h1[k] * row[j];
  }
  float y = b3_;
  for (int j = 0; j < h2_; ++j) {
    h2[j] = relu(h2[j]);
    y += h2[j] * w3_[static_cast<std::size_t>(j)];
  }
  if (a1) a1->assign(h1, h1 + h1_);
  if (a2) a2->assign(h2, h2 + h2_);
  return y;
}

double TimingNetwork::duration(const std::vector<std::string>& words, std::size_t i) const {
  if (!trained() || i >= words.size()) return 0;
  return std::max(0.0f, forward(features(words, i), nullptr, nullptr)) / kOutScale;
}

std::vector<double> TimingNetwork::durations(const std::vector<std::string>& words, int rate) const {
  std::vector<double> out(words.size());
  if (!trained()) return out;
  double k = rates.factor(rate);
  Sentence sentence(words);
  for (std::size_t i = 0; i < words.size(); ++i) out[i] = std::max(0.0f, forward(features(sentence, i), nullptr, nullptr)) / kOutScale * k;
  return out;
}

void TimingNetwork::train(const std::vector<Utterance>& data, const TrainOptions& o, const Progress& progress) {
  h1_ = std::clamp(o.hidden1, 4, 256);
  h2_ = std::clamp(o.hidden2, 2, 256);
  const auto H1 = static_cast<std::size_t>(h1_), H2 = static_cast<std::size_t>(h2_);
  std::mt19937 rng(o.seed);
  auto init = [&](std::vector<float>& t, std::size_t n, float sd) {
    std::normal_distribution<float> g(0, sd);
    t.resize(n);
    for (float& v : t) v = g(rng);
  };
  init(embed_, kBuckets * H1, 0.05f);
  init(dense_, kDense * H1, 1.0f / std::sqrt(static_cast<float>(kDense)));
  b1_.assign(H1, 0.1f);
  init(w2_, H1 * H2, std::sqrt(2.0f / h1_));
  b2_.assign(H2, 0.1f);
  init(w3_, H2, std::sqrt(1.0f / h2_));

  // One sentence: the features and durations (in network units) of its words.
  struct Measured {
    std::vector<Features> f;
    std::vector<float> y;
  };
  std::vector<Measured> sentences;
  double mean = 0;
  std::size_t n_words = 0;
  for (const Utterance& u : data) {
    if (u.words.empty()) continue;
    Measured s;
    Sentence letters(u.words);
    for (std::size_t i = 0; i < u.words.size(); ++i) {
      s.f.push_back(features(letters, i));
      s.y.push_back(static_cast<float>(u.duration(i)) * kOutScale);
      mean += s.y.back();
    }
    n_words += s.y.size();
    sentences.push_back(std::move(s));
  }
  if (sentences.empty()) return;
  b3_ = static_cast<float>(mean / static_cast<double>(n_words)) * 0.5f;
  const float delta = static_cast<float>(o.huber) * kOutScale;
  const auto onset_weight = static_cast<float>(o.onset_weight);

  std::vector<float> g_embed(embed_.size()), g_dense(dense_.size()), g_b1(b1_.size()), g_w2(w2_.size()), g_b2(b2_.size()), g_w3(w3_.size());
  float g_b3 = 0;
  Adam a_embed, a_dense, a_b1, a_w2, a_b2, a_w3;
  a_embed.init(embed_.size()), a_dense.init(dense_.size()), a_b1.init(b1_.size()), a_w2.init(w2_.size()), a_b2.init(b2_.size()), a_w3.init(w3_.size());
  float m_b3 = 0, v_b3 = 0;
  std::vector<std::uint16_t> touched;
  std::vector<char> is_touched(kBuckets, 0);
  std::vector<float> a1, a2, d1(H1), d2(H2);
  std::vector<std::vector<float>> acts1, acts2;  // per word of the sentence
  std::vector<float> out, slope;
  std::vector<std::size_t> order(sentences.size());
  std::iota(order.begin(), order.end(), 0);
  constexpr std::size_t kBatchWords = 32;  // a step after at least this many words (whole sentences)
  const int epochs = std::max(o.epochs, 1);
  // Progress and the learning-rate schedule count words (the number of steps depends on the shuffle).
  const std::size_t total_words = n_words * static_cast<std::size_t>(epochs);
  std::size_t words_done = 0, step = 0;
  int t = 0;

  // Gradient of one word with output slope `dy` into the accumulators.
  auto backward = [&](const Features& f, const std::vector<float>& x1, const std::vector<float>& x2, float dy) {
    g_b3 += dy;
    for (std::size_t j = 0; j < H2; ++j) {
      g_w3[j] += dy * x2[j];
      d2[j] = x2[j] > 0 ? dy * w3_[j] : 0;
      g_b2[j] += d2[j];
    }
    for (std::size_t i = 0; i < H1; ++i) {
      float acc = 0;
      const float ai = x1[i];
      float* gw = &g_w2[i * H2];
      const float* w = &w2_[i * H2];
      for (std::size_t j = 0; j < H2; ++j) {
        gw[j] += ai * d2[j];
        acc += w[j] * d2[j];
      }
      d1[i] = ai > 0 ? acc : 0;
      g_b1[i] += d1[i];
    }
    for (int q = 0; q < f.n_sparse; ++q) {
      std::uint16_t r = f.sparse[static_cast<std::size_t>(q)];
      if (!is_touched[r]) is_touched[r] = 1, touched.push_back(r);
      float* g = &g_embed[r * H1];
      for (std::size_t i = 0; i < H1; ++i) g[i] += d1[i];
    }
    for (std::size_t k = 0; k < static_cast<std::size_t>(kDense); ++k) {
      float x = f.dense[k];
      if (x == 0) continue;
      float* g = &g_dense[k * H1];
      for (std::size_t i = 0; i < H1; ++i) g[i] += x * d1[i];
    }
  };
  auto apply = [&](std::size_t words_in_batch, int epoch) {
    ++t;
    words_done += words_in_batch;
    double frac = static_cast<double>(words_done) / static_cast<double>(total_words);
    float lr = static_cast<float>(o.learning_rate * (0.05 + 0.95 * 0.5 * (1 + std::cos(3.14159265358979 * std::min(frac, 1.0)))));
    // The gradients are sums over the batch's words: scale them to a mean.
    const float scale = 1.0f / static_cast<float>(words_in_batch);
    auto scaled = [&](std::vector<float>& g) { for (float& v : g) v *= scale; };
    scaled(g_dense), scaled(g_b1), scaled(g_w2), scaled(g_b2), scaled(g_w3);
    g_b3 *= scale;
    AdamStep s(lr, t);
    for (std::uint16_t r : touched) {
      for (std::size_t i = 0; i < H1; ++i) g_embed[r * H1 + i] *= scale, a_embed.step(embed_.data(), g_embed.data(), r * H1 + i, s);
      is_touched[r] = 0;
    }
    touched.clear();
    a_dense.step_all(dense_, g_dense, s);
    a_b1.step_all(b1_, g_b1, s);
    a_w2.step_all(w2_, g_w2, s);
    a_b2.step_all(b2_, g_b2, s);
    a_w3.step_all(w3_, g_w3, s);
    m_b3 = 0.9f * m_b3 + 0.1f * g_b3;
    v_b3 = 0.999f * v_b3 + 0.001f * g_b3 * g_b3;
    b3_ -= s.lr * m_b3 * s.c1 / (std::sqrt(v_b3 * s.c2) + 1e-8f);
    g_b3 = 0;
    if (progress && (++step % 256 == 0)) progress(words_done, total_words, "training epoch " + std::to_string(epoch + 1));
  };

  for (int epoch = 0; epoch < epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    std::size_t in_batch = 0;
    for (std::size_t si : order) {
      const Measured& sen = sentences[si];
      const std::size_t n = sen.y.size();
      acts1.resize(n), acts2.resize(n), out.resize(n), slope.resize(n);
      for (std::size_t i = 0; i < n; ++i) out[i] = forward(sen.f[i], &acts1[i], &acts2[i]);
      // Each word's own error, and the error of every later onset (the running sum up to it), which
      // each earlier word shares: slope_i = l'(r_i) + w/n * sum over k > i of l'(E_k).
      float onset_error = 0, later = 0;
      std::vector<float>& own = slope;
      for (std::size_t i = 0; i < n; ++i) own[i] = huber_slope(out[i] - sen.y[i], delta);
      std::vector<float> cumulative(n);
      for (std::size_t i = 0; i < n; ++i) onset_error += out[i] - sen.y[i], cumulative[i] = huber_slope(onset_error, delta);
      const float share = onset_weight / static_cast<float>(n);
      for (std::size_t i = n; i-- > 0;) {
        later += cumulative[i];
        backward(sen.f[i], acts1[i], acts2[i], own[i] + share * later);
      }
      in_batch += n;
      if (in_batch >= kBatchWords) apply(in_batch, epoch), in_batch = 0;
    }
    if (in_batch > 0) apply(in_batch, epoch);
  }
  if (progress) progress(total_words, total_words, "training epoch " + std::to_string(epochs));
}

double TimingNetwork::mean_error(const std::vector<Utterance>& data) const {
  double sum = 0;
  std::size_t n = 0;
  for (const Utterance& u : data)
    for (std::size_t i = 0; i < u.words.size(); ++i, ++n) sum += std::fabs(duration(u.words, i) - u.duration(i));
  return n ? sum / static_cast<double>(n) : 0;
}

bool TimingNetwork::save(const std::filesystem::path& file, std::string* error) const {
  Writer w;
  if (!open_writer(w, file, kMagicOurs, error)) return false;
  w.str(voice);
  w.rates(rates);
  w.u32(static_cast<std::uint32_t>(h1_));
  w.u32(static_cast<std::uint32_t>(h2_));
  w.tensor(embed_), w.tensor(dense_), w.tensor(b1_), w.tensor(w2_), w.tensor(b2_), w.tensor(w3_);
  w.f32(b3_);
  w.out.flush();
  if (!w.out) {
    if (error) *error = "cannot write " + file.string();
    return false;
  }
  return true;
}

bool TimingNetwork::load(const std::filesystem::path& file, std::string* error) {
  Reader r;
  if (!open_reader(r, file, kMagicOurs, error)) return false;
  TimingNetwork n;
  n.voice = r.str();
  n.rates = r.rates();
  n.h1_ = static_cast<int>(r.u32());
  n.h2_ = static_cast<int>(r.u32());
  if (!r.ok || n.h1_ < 1 || n.h1_ > 256 || n.h2_ < 1 || n.h2_ > 256) {
    if (error) *error = file.string() + ": damaged weights file";
    return false;
  }
  auto h1 = static_cast<std::size_t>(n.h1_), h2 = static_cast<std::size_t>(n.h2_);
  n.embed_ = r.tensor(kBuckets * h1);
  n.dense_ = r.tensor(kDense * h1);
  n.b1_ = r.tensor(h1);
  n.w2_ = r.tensor(h1 * h2);
  n.b2_ = r.tensor(h2);
  n.w3_ = r.tensor(h2);
  n.b3_ = r.f32();
  if (!r.ok) {
    if (error) *error = file.string() + ": damaged weights file";
    return false;
  }
  *this = std::move(n);
  return true;
}

// ------------------------------------------------------------------------------------------------
// ThesisNetworks

namespace {

// Letter codes as the thesis used them (ASCII, capitals ignored), scaled to 0..1.
std::vector<float> letter_codes(const std::string& core, int length) {
  std::vector<float> x;
  for (std::uint32_t c : code_points(core)) {
    float v;
    if (c >= 'a' && c <= 'z') v = static_cast<float>(c - 'a' + 1);
    else if (c >= '0' && c <= '9') v = 27.0f + static_cast<float>(c - '0') * 0.1f;
    else if (c == 0x10D || c == 0x107) v = 3.5f;  // č ć
    else if (c == 0x161) v = 19.5f;               // š
    else if (c == 0x17E) v = 26.5f;               // ž
    else if (c == 0x111) v = 4.5f;                // đ
    else v = 28.0f;
    x.push_back(v / 28.0f);
    if (static_cast<int>(x.size()) == length) break;
  }
  return x;
}

}  // namespace

float ThesisNetworks::Net::run(const std::vector<float>& x, std::vector<float>* h) const {
  if (h) h->resize(static_cast<std::size_t>(hidden));
  float y = b2;
  for (int j = 0; j < hidden; ++j) {
    float a = b1[static_cast<std::size_t>(j)];
    for (int i = 0; i < inputs; ++i) a += w1[static_cast<std::size_t>(j * inputs + i)] * x[static_cast<std::size_t>(i)];
    a = sigmoid(a);
    if (h) (*h)[static_cast<std::size_t>(j)] = a;
    y += w2[static_cast<std::size_t>(j)] * a;
  }
  return sigmoid(y);
}

double ThesisNetworks::duration(const std::string& token) const {
  std::string core = core_word(token);
  if (core.empty() || nets_.empty()) return 0;
  int len = std::min(static_cast<int>(utf8_length(core)), kMaxLength);
  bool punct = punctuation_class(token) != 0;
  const Net& net = nets_[static_cast<std::size_t>(2 * (len - 1) + (punct ? 1 : 0))];
  return net.run(letter_codes(core, len)) * kMaxDuration;
}

std::vector<double> ThesisNetworks::durations(const std::vector<std::string>& words, int rate) const {
  std::vector<double> out(words.size());
  double k = rates.factor(rate);
  for (std::size_t i = 0; i < words.size(); ++i) out[i] = duration(words[i]) * k;
  return out;
}

void ThesisNetworks::train(const std::vector<Utterance>& data, int epochs, std::uint32_t seed, const Progress& progress) {
  std::mt19937 rng(seed);
  nets_.assign(2 * kMaxLength, {});
  std::vector<std::vector<std::pair<std::vector<float>, float>>> sets(nets_.size());
  for (const Utterance& u : data)
    for (std::size_t i = 0; i < u.words.size(); ++i) {
      std::string core = core_word(u.words[i]);
      if (core.empty()) continue;
      int len = std::min(static_cast<int>(utf8_length(core)), kMaxLength);
      std::size_t k = static_cast<std::size_t>(2 * (len - 1) + (punctuation_class(u.words[i]) != 0 ? 1 : 0));
      sets[k].emplace_back(letter_codes(core, len), static_cast<float>(std::clamp(u.duration(i) / kMaxDuration, 0.0, 1.0)));
    }
  std::size_t total = 0, done = 0;
  for (const auto& s : sets) total += s.size() * static_cast<std::size_t>(epochs);
  for (std::size_t k = 0; k < nets_.size(); ++k) {
    Net& n = nets_[k];
    n.inputs = static_cast<int>(k / 2) + 1;
    n.hidden = 15 * n.inputs;  // thesis: 105 hidden units for seven letters
    std::normal_distribution<float> g(0, 1.0f / std::sqrt(static_cast<float>(n.inputs)));
    n.w1.resize(static_cast<std::size_t>(n.hidden * n.inputs));
    for (float& v : n.w1) v = g(rng);
    n.b1.assign(static_cast<std::size_t>(n.hidden), 0);
    std::normal_distribution<float> g2(0, 1.0f / std::sqrt(static_cast<float>(n.hidden)));
    n.w2.resize(static_cast<std::size_t>(n.hidden));
    for (float& v : n.w2) v = g2(rng);
    auto& set = sets[k];
    float mean = 0;
    for (auto& s : set) mean += s.second;
    n.b2 = set.empty() ? -1.0f : std::log(std::max(1e-3f, mean / set.size()) / std::max(1e-3f, 1 - mean / set.size()));
    std::vector<float> h;
    std::vector<std::size_t> order(set.size());
    std::iota(order.begin(), order.end(), 0);
    for (int e = 0; e < epochs; ++e) {
      std::shuffle(order.begin(), order.end(), rng);
      float lr = 0.5f * (1.0f - 0.9f * static_cast<float>(e) / static_cast<float>(std::max(epochs, 1)));  // plain online back-propagation
      for (std::size_t idx : order) {
        const auto& [x, target] = set[idx];
        float y = n.run(x, &h);
        float dy = (y - target) * y * (1 - y);
        for (int j = 0; j < n.hidden; ++j) {
          float hj = h[static_cast<std::size_t>(j)];
          float dh = dy * n.w2[static_cast<std::size_t>(j)] * hj * (1 - hj);
          n.w2[static_cast<std::size_t>(j)] -= lr * dy * hj;
          n.b1[static_cast<std::size_t>(j)] -= lr * dh;
          for (int i = 0; i < n.inputs; ++i) n.w1[static_cast<std::size_t>(j * n.inputs + i)] -= lr * dh * x[static_cast<std::size_t>(i)];
        }
        n.b2 -= lr * dy;
      }
      done += set.size();
      if (progress) progress(done, total, "thesis networks, length " + std::to_string(n.inputs));
    }
  }
}

bool ThesisNetworks::save(const std::filesystem::path& file, std::string* error) const {
  Writer w;
  if (!open_writer(w, file, kMagicThesis, error)) return false;
  w.str(voice);
  w.rates(rates);
  w.u32(static_cast<std::uint32_t>(nets_.size()));
  for (const Net& n : nets_) {
    w.u32(static_cast<std::uint32_t>(n.inputs));
    w.u32(static_cast<std::uint32_t>(n.hidden));
    w.tensor(n.w1), w.tensor(n.b1), w.tensor(n.w2);
    w.f32(n.b2);
  }
  w.out.flush();
  return static_cast<bool>(w.out) || (error && (*error = "cannot write " + file.string()).empty());
}

bool ThesisNetworks::load(const std::filesystem::path& file, std::string* error) {
  Reader r;
  if (!open_reader(r, file, kMagicThesis, error)) return false;
  ThesisNetworks t;
  t.voice = r.str();
  t.rates = r.rates();
  std::uint32_t count = r.u32();
  if (!r.ok || count != 2 * kMaxLength) {
    if (error) *error = file.string() + ": damaged weights file";
    return false;
  }
  t.nets_.resize(count);
  for (Net& n : t.nets_) {
    n.inputs = static_cast<int>(r.u32());
    n.hidden = static_cast<int>(r.u32());
    if (!r.ok || n.inputs < 1 || n.inputs > kMaxLength || n.hidden != 15 * n.inputs) {
      if (error) *error = file.string() + ": damaged weights file";
      return false;
    }
    auto in = static_cast<std::size_t>(n.inputs), hid = static_cast<std::size_t>(n.hidden);
    n.w1 = r.tensor(in * hid);
    n.b1 = r.tensor(hid);
    n.w2 = r.tensor(hid);
    n.b2 = r.f32();
  }
  if (!r.ok) {
    if (error) *error = file.string() + ": damaged weights file";
    return false;
  }
  *this = std::move(t);
  return true;
}

// ------------------------------------------------------------------------------------------------

TimingEval evaluate(const DurationModel& model, const std::vector<Utterance>& data, double interval, int rate) {
  TimingEval ev;
  ev.interval = interval;
  std::size_t n80 = 0, n40 = 0, n10 = 0;
  double sum = 0;
  ev.smallest = 1e9;
  for (const Utterance& u : data) {
    // The sync word: the word whose actual onset is nearest the interval (within a quarter second).
    std::size_t best = 0;
    double best_gap = 1e9;
    for (std::size_t i = 1; i < u.starts.size(); ++i) {
      double gap = std::fabs(u.starts[i] - interval);
      if (gap < best_gap && core_word(u.words[i]) != "") best_gap = gap, best = i;
    }
    if (best == 0 || best_gap > 0.25) continue;
    std::vector<double> d = model.durations(std::vector<std::string>(u.words.begin(), u.words.end()), rate);
    double predicted = 0;
    for (std::size_t i = 0; i < best; ++i) predicted += d[i];
    double err = std::fabs(predicted - u.starts[best]);
    ++ev.handled;
    n80 += err <= 0.080;
    n40 += err <= 0.040;
    n10 += err <= 0.010;
    sum += err;
    ev.largest = std::max(ev.largest, err);
    ev.smallest = std::min(ev.smallest, err);
  }
  if (ev.handled) {
    double n = static_cast<double>(ev.handled);
    ev.within80 = n80 / n, ev.within40 = n40 / n, ev.within10 = n10 / n, ev.mean = sum / n;
  } else {
    ev.smallest = 0;
  }
  return ev;
}

std::filesystem::path timing_weights_path(const std::string& voice, bool thesis) {
  std::string name;
  for (char c : voice) name += (std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '_') ? c : '_';
  if (name.empty()) name = "default";
  return project_dir() / "assets" / "timing" / (name + (thesis ? ".thesis.net" : ".net"));
}

}  // namespace dubravka::realizer::speech
