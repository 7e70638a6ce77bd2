// TimingNetwork inference and its weights file.
#include "dubravka/realizer/speech/word_timing.hpp"

#include "timing_detail.hpp"

namespace dubravka::realizer::speech {
using namespace timing_detail;

float TimingNetwork::forward(const Features& f, std::vector<float>* a1, std::vector<float>* a2) const {
  float h1[256];
  float h2[256];
  float direct = 0;
  for (int j = 0; j < h1_; ++j) h1[j] = b1_[static_cast<std::size_t>(j)];
  for (int s = 0; s < f.n_sparse; ++s) {
    const std::size_t bucket = f.sparse[static_cast<std::size_t>(s)];
    direct += lin_[bucket];
    const float* row = &embed_[bucket * static_cast<std::size_t>(h1_)];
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
  float y = b3_ + direct;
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
  for (std::size_t i = 0; i < words.size(); ++i) out[i] = std::max(0.0f, forward(f[i], nullptr, nullptr)) / kOutScale * k;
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
  if (!open_writer(w, file, version_ >= 7 ? kMagicOurs : kMagicOursV6, error)) return false;
  w.str(voice);
  w.rates(rates);
  w.u32(static_cast<std::uint32_t>(h1_));
  w.u32(static_cast<std::uint32_t>(h2_));
  const std::size_t dense_rows = static_cast<std::size_t>(version_ >= 7 ? kDense : kDenseV6);
  w.tensor(embed_), w.tensor(lin_), w.tensor({dense_.begin(), dense_.begin() + static_cast<std::ptrdiff_t>(dense_rows * static_cast<std::size_t>(h1_))});
  w.tensor(b1_), w.tensor(w2_), w.tensor(b2_), w.tensor(w3_);
  w.f32(b3_);
  if (version_ >= 7) {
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
  if (!open_reader(r, file, kMagicOurs, error, "6", &version)) return false;
  TimingNetwork n;
  n.version_ = version - '0';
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
  n.lin_ = r.tensor(kBuckets);
  n.dense_ = r.tensor((n.version_ >= 7 ? kDense : kDenseV6) * h1);
  n.dense_.resize(kDense * h1, 0.0f);  // v6: the inputs it does not read stay 0
  n.b1_ = r.tensor(h1);
  n.w2_ = r.tensor(h1 * h2);
  n.b2_ = r.tensor(h2);
  n.w3_ = r.tensor(h2);
  n.b3_ = r.f32();
  if (n.version_ >= 7) {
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
