// ThesisNetworks: the thesis layout (baseline), per word length and punctuation.
#include "dubravka/realizer/speech/word_timing.hpp"

#include <numeric>
#include <random>

#include "timing_detail.hpp"

namespace dubravka::realizer::speech {
using namespace timing_detail;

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

}  // namespace dubravka::realizer::speech
