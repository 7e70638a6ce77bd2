// TimingNetwork training: Adam on whole sentences, Huber loss on each word and on every onset.
#include "dubravka/realizer/speech/word_timing.hpp"

#include <numeric>
#include <random>

#include "timing_detail.hpp"

namespace dubravka::realizer::speech {
using namespace timing_detail;

namespace {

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

}  // namespace

// One training item: the features and durations (in network units) of its words.
struct TimingNetwork::Measured {
  std::vector<Features> f;
  std::vector<float> y;
};

void TimingNetwork::train(const std::vector<Utterance>& data, const TrainOptions& o, const Progress& progress) {
  // v6 files when the settings are v6's (the committed networks stay byte for byte), v8 when they are not.
  version_ = o.version == 7 ? 7 : (o.version >= 8 || !o.identity_on_final || o.members > 1) ? 8 : 6;
  identity_on_final_ = o.identity_on_final;
  members_.clear();
  std::vector<Measured> sentences;
  double mean = 0;
  std::size_t n_words = 0;
  for (std::size_t k = 0; k < data.size(); ++k) {
    const Utterance& u = data[k];
    if (progress && (k % 256 == 0 || k + 1 == data.size())) progress(k + 1, data.size(), "phonemes");
    if (u.words.empty()) continue;
    // espeak-ng now and then reports a clause's last word after the next one ("do so. Life"): such an
    // utterance would teach a negative duration and a long one beside it.
    if (!std::is_sorted(u.starts.begin(), u.starts.end()) || u.starts.back() > u.end) continue;
    Measured s;
    s.f = features_of(u.words, phonemize(u.words));
    for (std::size_t i = 0; i < u.words.size(); ++i) {
      s.y.push_back(static_cast<float>(u.duration(i)) * kOutScale);
      mean += s.y.back();
    }
    n_words += s.y.size();
    sentences.push_back(std::move(s));
  }
  if (sentences.empty()) return;
  const int count = std::clamp(o.members, 1, 16);
  for (int m = 0; m < count; ++m) {
    Layers& net = members_.emplace_back();
    net.b3 = static_cast<float>(mean / static_cast<double>(n_words)) * 0.5f;
    const std::string what = count > 1 ? "network " + std::to_string(m + 1) + "/" + std::to_string(count) + ", " : "";
    train_member(net, sentences, version_ == 7 ? kDense : kDenseV6, o, o.seed + static_cast<std::uint32_t>(m), what, progress);
  }
}

void TimingNetwork::train_member(Layers& net, const std::vector<Measured>& sentences, int dense_inputs, const TrainOptions& o,
                                 std::uint32_t seed, const std::string& what, const Progress& progress) {
  net.h1 = std::clamp(o.hidden1, 4, 256);
  net.h2 = std::clamp(o.hidden2, 2, 256);
  const auto H1 = static_cast<std::size_t>(net.h1), H2 = static_cast<std::size_t>(net.h2);
  std::mt19937 rng(seed);
  auto init = [&](std::vector<float>& t, std::size_t count, float sd) {
    std::normal_distribution<float> g(0, sd);
    t.resize(count);
    for (float& v : t) v = g(rng);
  };
  init(net.embed, kBuckets * H1, 0.05f);
  net.lin.assign(kBuckets, 0.0f);
  init(net.dense, static_cast<std::size_t>(dense_inputs) * H1, 1.0f / std::sqrt(static_cast<float>(dense_inputs)));
  net.dense.resize(kDense * H1, 0.0f);  // v6, v8: the inputs they do not read
  net.b1.assign(H1, 0.1f);
  init(net.w2, H1 * H2, std::sqrt(2.0f / net.h1));
  net.b2.assign(H2, 0.1f);
  init(net.w3, H2, std::sqrt(1.0f / net.h2));
  std::size_t n_words = 0;
  for (const Measured& s : sentences) n_words += s.y.size();
  const float delta = static_cast<float>(o.huber) * kOutScale;
  const auto onset_weight = static_cast<float>(o.onset_weight);

  std::vector<float> g_embed(net.embed.size()), g_lin(net.lin.size()), g_dense(net.dense.size()), g_b1(net.b1.size()), g_w2(net.w2.size()), g_b2(net.b2.size()), g_w3(net.w3.size());
  float g_b3 = 0;
  Adam a_embed, a_lin, a_dense, a_b1, a_w2, a_b2, a_w3;
  a_embed.init(net.embed.size()), a_lin.init(net.lin.size()), a_dense.init(net.dense.size()), a_b1.init(net.b1.size()), a_w2.init(net.w2.size()), a_b2.init(net.b2.size()), a_w3.init(net.w3.size());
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
      d2[j] = x2[j] > 0 ? dy * net.w3[j] : 0;
      g_b2[j] += d2[j];
    }
    for (std::size_t i = 0; i < H1; ++i) {
      float acc = 0;
      const float ai = x1[i];
      float* gw = &g_w2[i * H2];
      const float* w = &net.w2[i * H2];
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
      g_lin[r] += dy;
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
      for (std::size_t i = 0; i < H1; ++i) g_embed[r * H1 + i] *= scale, a_embed.step(net.embed.data(), g_embed.data(), r * H1 + i, s);
      g_lin[r] *= scale, a_lin.step(net.lin.data(), g_lin.data(), r, s);
      is_touched[r] = 0;
    }
    touched.clear();
    a_dense.step_all(net.dense, g_dense, s);
    a_b1.step_all(net.b1, g_b1, s);
    a_w2.step_all(net.w2, g_w2, s);
    a_b2.step_all(net.b2, g_b2, s);
    a_w3.step_all(net.w3, g_w3, s);
    m_b3 = 0.9f * m_b3 + 0.1f * g_b3;
    v_b3 = 0.999f * v_b3 + 0.001f * g_b3 * g_b3;
    net.b3 -= s.lr * m_b3 * s.c1 / (std::sqrt(v_b3 * s.c2) + 1e-8f);
    g_b3 = 0;
    if (progress && (++step % 256 == 0)) progress(words_done, total_words, what + "training epoch " + std::to_string(epoch + 1));
  };

  for (int epoch = 0; epoch < epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    std::size_t in_batch = 0;
    for (std::size_t si : order) {
      const Measured& sen = sentences[si];
      const std::size_t n = sen.y.size();
      acts1.resize(n), acts2.resize(n), out.resize(n), slope.resize(n);
      for (std::size_t i = 0; i < n; ++i) out[i] = net.forward(sen.f[i], &acts1[i], &acts2[i]);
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
  if (progress) progress(total_words, total_words, what + "training epoch " + std::to_string(epochs));
}

std::unordered_set<std::string> validation_texts(const std::vector<std::string>& sentences, const std::vector<std::string>& joined) {
  std::unordered_set<std::string> out;
  std::size_t k = 0;
  for (std::size_t j = 0; j < joined.size(); ++j) {
    const std::string& u = joined[j];
    auto begins_at = [&](std::size_t pos, const std::string& s) {
      return u.compare(pos, s.size(), s) == 0 && (pos + s.size() == u.size() || u[pos + s.size()] == ' ');
    };
    while (k < sentences.size() && !begins_at(0, sentences[k])) ++k;  // sentences too long to join
    const bool validation = j % 10 == 9;
    if (validation) out.insert(u);
    for (std::size_t pos = 0; k < sentences.size() && pos < u.size() && begins_at(pos, sentences[k]); ++k) {
      if (validation) out.insert(sentences[k]);
      pos += sentences[k].size() + 1;
    }
  }
  return out;
}

}  // namespace dubravka::realizer::speech
