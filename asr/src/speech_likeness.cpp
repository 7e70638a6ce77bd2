#include "speech_likeness.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace dubravka::asr {
namespace {

constexpr int kFft = 512;
constexpr int kWindow = 400;  // 25 ms
constexpr int kHop = 160;     // 10 ms
constexpr int kBands = 18;    // log-spaced, 150 Hz .. 7 kHz
constexpr int kLag = 2;       // frames between the compared spectra (20 ms)
constexpr double kVoicedCorrelation = 0.6;
constexpr int kCoarse = 6;           // bands of three fine bands each
constexpr int kCoarseLag = 5;        // 50 ms: from one phone to the next
constexpr double kShapeRange = 30.0;  // dB below a frame's strongest band that still count (noise bands do not)

// Normalized autocorrelation peak over pitch lags of 70-400 Hz, on 32 ms from `start`.
double periodicity(std::span<const std::int16_t> x, std::size_t start) {
  constexpr std::size_t kLen = 512, kMinLag = 40, kMaxLag = 228, kWarm = 64;
  if (start + kLen + kMaxLag > x.size()) return 0;
  if (start <= kWarm) return 0;
  // Pre-emphasised and high-passed at 200 Hz: a low hum or a door's thump (50-120 Hz, nearly a sine)
  // is not a voice, whose harmonics keep their period above it. Low-passed at 1 kHz: above it a low
  // voice's period drifts by a cycle of its high harmonics within the window (a gliding 75 Hz "no"
  // correlated 0.3-0.5, and "No, thanks" in turned_away_stays had 7 voiced frames of 48). One pole for
  // the low-pass, two for the high-pass (with one, 3 of 15 generated door thumps were voiced).
  constexpr double kLow = 0.675, kHigh = 0.924;  // exp(-2 pi f / 16000), f = 1000 and 200 Hz
  std::array<double, kLen + kMaxLag> buf{};
  double low = 0, high = 0, prev = 0, high2 = 0, prev2 = 0;
  for (std::size_t i = start - kWarm; i < start + buf.size(); ++i) {
    low = kLow * low + (1 - kLow) * (x[i] - 0.95 * x[i - 1]);
    high = kHigh * (high + low - prev);
    prev = low;
    high2 = kHigh * (high2 + high - prev2);
    prev2 = high;
    if (i >= start) buf[i - start] = high2;
  }
  auto at = [&](std::size_t i) { return buf[i]; };
  double e0 = 0;
  for (std::size_t i = 0; i < kLen; ++i) e0 += at(i) * at(i);
  double best = 0;
  for (std::size_t lag = kMinLag; lag <= kMaxLag; ++lag) {
    double c = 0, e1 = 0;
    for (std::size_t i = 0; i < kLen; ++i) {
      c += at(i) * at(i + lag);
      e1 += at(i + lag) * at(i + lag);
    }
    if (e0 > 0 && e1 > 0) best = std::max(best, c / std::sqrt(e0 * e1));
  }
  return best;
}

void fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double ang = -2 * std::numbers::pi / static_cast<double>(len);
    const std::complex<double> wl(std::cos(ang), std::sin(ang));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1);
      for (std::size_t k = 0; k < len / 2; ++k, w *= wl) {
        auto u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
      }
    }
  }
}

}  // namespace

SpeechLikeness measure_speech_likeness(std::span<const std::int16_t> samples) {
  SpeechLikeness out;
  std::array<int, kBands + 1> edge{};
  for (int b = 0; b <= kBands; ++b) {
    const double hz = 150.0 * std::pow(7000.0 / 150.0, static_cast<double>(b) / kBands);
    edge[static_cast<std::size_t>(b)] = static_cast<int>(std::lround(hz * kFft / 16000.0));
  }
  std::vector<std::array<double, kCoarse>> coarse;  // the same over wide bands: formants, not harmonics
  std::vector<std::array<double, kBands>> shape;  // band log energies minus their mean, dB
  std::vector<double> level;                       // frame level, dB
  std::vector<double> tilt;                        // energy above 3 kHz minus energy below it, dB
  std::vector<std::complex<double>> buf(kFft);
  for (std::size_t start = 0; start + kWindow <= samples.size(); start += kHop) {
    std::fill(buf.begin(), buf.end(), 0.0);
    for (int i = 0; i < kWindow; ++i) {
      const double hann = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * i / (kWindow - 1));
      buf[static_cast<std::size_t>(i)] = hann * samples[start + static_cast<std::size_t>(i)];
    }
    fft(buf);
    std::array<double, kBands> s{};
    double total = 0, mean = 0;
    for (int b = 0; b < kBands; ++b) {
      double e = 1.0;  // a floor: one unit of energy per band
      for (int k = edge[static_cast<std::size_t>(b)]; k < std::max(edge[static_cast<std::size_t>(b) + 1], edge[static_cast<std::size_t>(b)] + 1); ++k)
        e += std::norm(buf[static_cast<std::size_t>(k)]);
      total += e;
      s[static_cast<std::size_t>(b)] = 10 * std::log10(e);
      mean += s[static_cast<std::size_t>(b)] / kBands;
    }
    const double top = *std::max_element(s.begin(), s.end());
    mean = 0;
    for (auto& x : s) mean += (x = std::max(x, top - kShapeRange)) / kBands;
    for (auto& x : s) x -= mean;
    std::array<double, kCoarse> c{};
    for (int b = 0; b < kBands; ++b) c[static_cast<std::size_t>(b * kCoarse / kBands)] += s[static_cast<std::size_t>(b)] * kCoarse / kBands;
    double low = 1.0, high = 1.0;
    const int split = 3000 * kFft / 16000;
    for (int k = edge[0]; k < edge[kBands]; ++k) (k < split ? low : high) += std::norm(buf[static_cast<std::size_t>(k)]);
    tilt.push_back(10 * std::log10(high / low));
    coarse.push_back(c);
    shape.push_back(s);
    level.push_back(10 * std::log10(total));
  }
  if (level.empty()) return out;
  std::vector<double> sorted = level;
  const auto k = static_cast<std::size_t>(0.05 * static_cast<double>(sorted.size() - 1));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end(), std::greater<>());
  const double loud = sorted[k] - 12.0;
  const auto q = static_cast<std::size_t>(0.9 * static_cast<double>(sorted.size() - 1));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(q), sorted.end(), std::greater<>());
  const double background = sorted[q];  // the quietest 10 %: the room before and after the sound
  int above = 0, hiss = 0;
  for (std::size_t f = 0; f < level.size(); ++f) {
    if (level[f] < background + 15.0) continue;
    ++above;
    if (tilt[f] >= -6.0) ++hiss;
  }
  out.hiss_fraction = above > 0 ? static_cast<double>(hiss) / above : 0.0;
  double change = 0;
  int pairs = 0, voiced = 0, coarse_pairs = 0;
  double coarse_change = 0;
  for (std::size_t f = 0; f < level.size(); ++f) {
    if (level[f] < loud) continue;
    ++out.loud_frames;
    if (periodicity(samples, f * kHop) >= kVoicedCorrelation) ++voiced;
    if (f >= kCoarseLag && level[f - kCoarseLag] >= loud) {
      double d = 0;
      for (int b = 0; b < kCoarse; ++b) d += std::pow(coarse[f][static_cast<std::size_t>(b)] - coarse[f - kCoarseLag][static_cast<std::size_t>(b)], 2);
      coarse_change += std::sqrt(d / kCoarse);
      ++coarse_pairs;
    }
    if (f < kLag || level[f - kLag] < loud) continue;
    double d = 0;
    for (int b = 0; b < kBands; ++b) d += std::pow(shape[f][static_cast<std::size_t>(b)] - shape[f - kLag][static_cast<std::size_t>(b)], 2);
    change += std::sqrt(d / kBands);
    ++pairs;
  }
  out.loud_seconds = out.loud_frames * 0.01;
  out.voiced_fraction = out.loud_frames > 0 ? static_cast<double>(voiced) / out.loud_frames : 0.0;
  out.spectral_change_db = pairs > 0 ? change / pairs : 0.0;
  out.formant_change_db = coarse_pairs > 0 ? coarse_change / coarse_pairs : 0.0;
  return out;
}

}  // namespace dubravka::asr
