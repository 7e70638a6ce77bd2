#include "classifier.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace dubravka::dialogue {
namespace {

// Set once and not tuned (typed9 tuned only the mix weight and the threshold, bench/README.md): enough
// passes to fit the examples, and a small L2 pull so that one rare word does not decide alone.
constexpr int kPasses = 30;
constexpr double kRate = 0.5;
constexpr double kL2 = 1e-4;

void softmax(std::vector<double>& z) {
  double top = *std::max_element(z.begin(), z.end()), sum = 0;
  for (auto& v : z) sum += (v = std::exp(v - top));
  for (auto& v : z) v /= sum;
}

}  // namespace

std::vector<std::string> classifier_features(const std::vector<std::string>& terms) {
  std::vector<std::string> out(terms.begin(), terms.end());
  for (std::size_t i = 0; i + 1 < terms.size(); ++i) out.push_back(terms[i] + "_" + terms[i + 1]);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void Classifier::train(const std::vector<Sample>& samples, std::size_t classes) {
  classes_ = classes;
  index_.clear();
  for (auto& s : samples)
    for (auto& f : s.features) index_.try_emplace(f, index_.size());
  w_.assign(index_.size() * classes, 0.0);
  bias_.assign(classes, 0.0);
  if (classes == 0 || samples.empty()) return;
  std::vector<std::vector<std::size_t>> rows;
  for (auto& s : samples) {
    auto& r = rows.emplace_back();
    for (auto& f : s.features) r.push_back(index_.at(f));
  }
  // A fixed shuffle (a multiplicative step through the samples), so that one category's examples
  // do not come in a block.
  std::vector<std::size_t> order(samples.size());
  std::iota(order.begin(), order.end(), 0);
  std::size_t step = 7919 % samples.size();
  while (step == 0 || std::gcd(step, samples.size()) != 1) step = (step + 1) % samples.size();
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = (i * step) % samples.size();
  std::vector<double> z(classes);
  for (int pass = 0; pass < kPasses; ++pass) {
    const double rate = kRate / (1.0 + pass * 0.2);
    for (auto at : order) {
      auto& r = rows[at];
      for (std::size_t c = 0; c < classes; ++c) z[c] = bias_[c];
      for (auto f : r)
        for (std::size_t c = 0; c < classes; ++c) z[c] += w_[f * classes + c];
      softmax(z);
      z[samples[at].label] -= 1.0;  // the gradient of the log loss over the scores
      for (std::size_t c = 0; c < classes; ++c) bias_[c] -= rate * z[c];
      for (auto f : r)
        for (std::size_t c = 0; c < classes; ++c) {
          double& w = w_[f * classes + c];
          w -= rate * (z[c] + kL2 * w);
        }
    }
  }
}

std::vector<double> Classifier::probabilities(const std::vector<std::string>& features,
                                              const std::vector<std::size_t>& among) const {
  std::vector<double> z(among.size(), 0.0);
  if (among.empty() || classes_ == 0) return z;
  for (std::size_t k = 0; k < among.size(); ++k) z[k] = bias_[among[k]];
  for (auto& f : features) {
    auto it = index_.find(f);
    if (it == index_.end()) continue;
    for (std::size_t k = 0; k < among.size(); ++k) z[k] += w_[it->second * classes_ + among[k]];
  }
  softmax(z);
  return z;
}

}  // namespace dubravka::dialogue
