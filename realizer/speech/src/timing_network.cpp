// TimingNetwork inference and its weights file.
#include "dubravka/realizer/speech/word_timing.hpp"

#include "timing_detail.hpp"

namespace dubravka::realizer::speech {
using namespace timing_detail;

float TimingNetwork::Layers::forward(const Features& f, std::vector<float>* a1, std::vector<float>* a2) const {
  float x1[256];
  float x2[256];
  float direct = 0;
  for (int j = 0; j < h1; ++j) x1[j] = b1[static_cast<std::size_t>(j)];
  for (int s = 0; s < f.n_sparse; ++s) {
    const std::size_t bucket = f.sparse[static_cast<std::size_t>(s)];
    direct += lin[bucket];
    const float* row = &embed[bucket * static_cast<std::size_t>(h1)];
    for (int j = 0; j < h1; ++j) x1[j] += row[j];
  }
  for (int k = 0; k < kDense; ++k) {
    float x = f.dense[static_cast<std::size_t>(k)];
    if (x == 0) continue;
    const float* row = &dense[static_cast<std::size_t>(k * h1)];
    for (int j = 0; j < h1; ++j) x1[j] += x * row[j];
  }
  for (int j = 0; j < h1; ++j) x1[j] = relu(x1[j]);
  for (int j = 0; j < h2; ++j) x2[j] = b2[static_cast<std::size_t>(j)];
  for (int k = 0; k < h1; ++k) {
    if (x1[k] == 0) continue;
    const float* row = &w2[static_cast<std::size_t>(k * h2)];
    for (int j = 0; j < h2; ++j) x2[j] += x1[k] * row[j];
  }
  float y = b3 + direct;
  for (int j = 0; j < h2; ++j) {
    x2[j] = relu(x2[j]);
    y += x2[j] * w3[static_cast<std::size_t>(j)];
  }
  if (a1) a1->assign(x1, x1 + h1);
  if (a2) a2->assign(x2, x2 + h2);
  return y;
}

double TimingNetwork::duration(const std::vector<std::string>& words, std::size_t i) const {
  if (!trained() || i >= words.size()) return 0;
  return durations(words, kReferenceRate)[i] / rates.factor(kReferenceRate);
}

std::vector<std::string> TimingNetwork::phonemize(const std::vector<std::string>& words) const {
  return phonemes_in_context(Tts::instance().phonemes(words, voice), Tts::instance().phoneme_stream(words, voice));
}

std::vector<double> TimingNetwork::durations(const std::vector<std::string>& words, int rate) const {
  if (!trained()) return std::vector<double>(words.size());
  return predict(words, phonemize(words), rate);
}

std::vector<double> TimingNetwork::predict(const std::vector<std::string>& words, const std::vector<std::string>& phonemes, int rate) const {
  std::vector<double> out(words.size());
  if (!trained()) return out;
  const double k = rates.factor(rate);
  std::vector<Features> f = features_of(words, phonemes);
  const float share = 1.0f / static_cast<float>(members_.size());
  for (std::size_t i = 0; i < words.size(); ++i) {
    float y = 0;
    for (const Layers& n : members_) y += std::max(0.0f, n.forward(f[i], nullptr, nullptr));
    out[i] = y * share / kOutScale * k;
  }
  return out;
}

double TimingNetwork::mean_error(const std::vector<Utterance>& data) const {
  double sum = 0;
  std::size_t n = 0;
  for (const Utterance& u : data) {
    std::vector<double> d = durations(u.words, kReferenceRate);
    for (std::size_t i = 0; i < u.words.size(); ++i, ++n) sum += std::fabs(d[i] / rates.factor(kReferenceRate) - u.duration(i));
  }
  return n ? sum / static_cast<double>(n) : 0;
}

bool TimingNetwork::save(const std::filesystem::path& file, std::string* error) const {
  Writer w;
  if (!open_writer(w, file, version_ >= 8 ? kMagicOurs : version_ == 7 ? kMagicOursV7 : kMagicOursV6, error)) return false;
  w.str(voice);
  w.rates(rates);
  const std::size_t dense_rows = static_cast<std::size_t>(version_ == 7 ? kDense : kDenseV6);
  if (version_ >= 8) {
    w.u32(identity_on_final_ ? 1u : 0u);  // flags: bit 0, a clause's last word reads its identity inputs
    w.u32(static_cast<std::uint32_t>(members_.size()));
  }
  for (const Layers& n : members_) {  // v6 and v7 files: the only one; v8: each member in turn
    w.u32(static_cast<std::uint32_t>(n.h1));
    w.u32(static_cast<std::uint32_t>(n.h2));
    w.tensor(n.embed), w.tensor(n.lin), w.tensor({n.dense.begin(), n.dense.begin() + static_cast<std::ptrdiff_t>(dense_rows * static_cast<std::size_t>(n.h1))});
    w.tensor(n.b1), w.tensor(n.w2), w.tensor(n.b2), w.tensor(n.w3);
    w.f32(n.b3);
  }
  if (version_ == 7) {
    w.u32(static_cast<std::uint32_t>(lengths.vowels.size()));
    for (auto [code, len] : lengths.vowels) w.u32(code), w.f32(len);
    for (float p : lengths.pauses) w.f32(p);
  }
  w.out.flush();
  if (!w.out) {
    if (error) *error = "cannot write " + file.string();
    return false;
  }
  return true;
}

bool TimingNetwork::load(const std::filesystem::path& file, std::string* error) {
  Reader r;
  char version = 0;
  if (!open_reader(r, file, kMagicOurs, error, "67", &version)) return false;
  TimingNetwork n;
  n.version_ = version - '0';
  n.voice = r.str();
  n.rates = r.rates();
  std::uint32_t members = 1;
  if (n.version_ >= 8) {
    n.identity_on_final_ = (r.u32() & 1u) != 0;
    members = r.u32();
    if (members < 1 || members > 16) r.ok = false;
  }
  for (std::uint32_t m = 0; r.ok && m < members; ++m) {
    Layers& l = n.members_.emplace_back();
    l.h1 = static_cast<int>(r.u32());
    l.h2 = static_cast<int>(r.u32());
    if (!r.ok || l.h1 < 1 || l.h1 > 256 || l.h2 < 1 || l.h2 > 256) {
      r.ok = false;
      break;
    }
    auto h1 = static_cast<std::size_t>(l.h1), h2 = static_cast<std::size_t>(l.h2);
    l.embed = r.tensor(kBuckets * h1);
    l.lin = r.tensor(kBuckets);
    l.dense = r.tensor((n.version_ == 7 ? kDense : kDenseV6) * h1);
    l.dense.resize(kDense * h1, 0.0f);  // v6, v8: the inputs they do not read stay 0
    l.b1 = r.tensor(h1);
    l.w2 = r.tensor(h1 * h2);
    l.b2 = r.tensor(h2);
    l.w3 = r.tensor(h2);
    l.b3 = r.f32();
  }
  if (r.ok && n.version_ == 7) {
    std::uint32_t vowels = r.u32();
    if (vowels > 4096) r.ok = false;
    for (std::uint32_t k = 0; r.ok && k < vowels; ++k) {
      std::uint32_t code = r.u32();
      n.lengths.vowels.emplace_back(code, r.f32());
    }
    for (float& p : n.lengths.pauses) p = r.f32();
  }
  if (!r.ok) {
    if (error) *error = file.string() + ": damaged weights file";
    return false;
  }
  *this = std::move(n);
  return true;
}

}  // namespace dubravka::realizer::speech
