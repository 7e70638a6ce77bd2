#include "nonspeech.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace dubravka::asr::testing {
namespace {

constexpr double kRate = 16000;
constexpr double kPi = std::numbers::pi;
using Signal = std::vector<double>;

struct Gen {
  std::mt19937 rng;
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  double gauss() { return std::normal_distribution<double>(0, 1)(rng); }
  int pick(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }
};

std::size_t samples_of(double s) { return static_cast<std::size_t>(s * kRate); }

// One-pole low-pass (a smaller `a` is darker) and its high-pass complement.
Signal lowpass(const Signal& x, double a) {
  Signal y(x.size());
  double s = 0;
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = s += a * (x[i] - s);
  return y;
}
Signal highpass(const Signal& x, double a) {
  Signal lo = lowpass(x, a), y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] - lo[i];
  return y;
}
// Two-pole resonator at `hz` with bandwidth `bw`.
Signal resonate(const Signal& x, double hz, double bw) {
  const double r = std::exp(-kPi * bw / kRate), c = 2 * r * std::cos(2 * kPi * hz / kRate);
  Signal y(x.size());
  double y1 = 0, y2 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    y[i] = (1 - r) * x[i] + c * y1 - r * r * y2;
    y2 = y1;
    y1 = y[i];
  }
  return y;
}
void add_at(Signal& into, const Signal& x, std::size_t at, double gain = 1.0) {
  if (into.size() < at + x.size()) into.resize(at + x.size(), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) into[at + i] += gain * x[i];
}
Signal noise(Gen& g, double seconds) {
  Signal x(samples_of(seconds));
  for (auto& v : x) v = g.gauss();
  return x;
}

Signal cough(Gen& g) {
  Signal out;
  const int bursts = g.pick(1, 3);
  std::size_t at = 0;
  for (int b = 0; b < bursts; ++b) {
    const double len = g.uniform(0.15, 0.35);
    Signal x = noise(g, len);
    // a glottal burst: noise through two broad resonances, sharp attack, quick decay
    Signal f = resonate(x, g.uniform(400, 900), 500);
    Signal f2 = resonate(x, g.uniform(1500, 2500), 800);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double t = static_cast<double>(i) / kRate;
      const double env = std::min(1.0, t / 0.01) * std::exp(-t / (len / 3));
      x[i] = (f[i] + 0.6 * f2[i] + 0.1 * x[i]) * env;
    }
    add_at(out, x, at);
    at += samples_of(len + g.uniform(0.08, 0.25));
  }
  return out;
}

Signal door(Gen& g) {
  const double len = g.uniform(0.4, 0.9);
  Signal x = noise(g, len), thump = lowpass(x, 0.02);
  const double f0 = g.uniform(50, 120), rattle_hz = g.uniform(900, 2500);
  Signal rattle = resonate(x, rattle_hz, 300);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) / kRate;
    x[i] = 8 * std::sin(2 * kPi * f0 * t) * std::exp(-t / 0.08) + 20 * thump[i] * std::exp(-t / 0.05) +
           0.6 * rattle[i] * std::exp(-t / 0.2) + 0.3 * x[i] * std::exp(-t / 0.01);
  }
  return x;
}

Signal music(Gen& g) {
  static const double scale[] = {0, 2, 4, 5, 7, 9, 11, 12, 14, 16};
  Signal out;
  const double base = g.uniform(180, 330), beat = g.uniform(0.18, 0.45);
  const int notes = g.pick(6, 12);
  const bool plucked = g.pick(0, 1) == 1;
  for (int n = 0; n < notes; ++n) {
    const double hz = base * std::pow(2.0, scale[g.pick(0, 9)] / 12.0);
    const double len = beat * g.pick(1, 2);
    Signal x(samples_of(len * 1.3));
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double t = static_cast<double>(i) / kRate;
      const double env = plucked ? std::exp(-t / 0.25) : std::min({1.0, t / 0.03, std::max(0.0, (len * 1.3 - t) / 0.1)});
      double s = 0;
      for (int k = 1; k <= 6; ++k) s += std::sin(2 * kPi * k * hz * t) / (k * k);
      x[i] = s * env;
    }
    add_at(out, x, samples_of(n * beat));
  }
  if (g.pick(0, 1)) {  // a bass line under it
    Signal bass(out.size());
    const double bhz = base / 2;
    for (std::size_t i = 0; i < bass.size(); ++i) bass[i] = 0.5 * std::sin(2 * kPi * bhz * static_cast<double>(i) / kRate);
    add_at(out, bass, 0);
  }
  return out;
}

Signal tone(Gen& g) {
  const int kind = g.pick(0, 3);
  const double len = g.uniform(0.5, 2.0), hz = g.uniform(300, 2500), hz2 = g.uniform(300, 2500);
  Signal x(samples_of(len));
  double phase = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) / kRate;
    double f = hz;
    if (kind == 1) f = hz + (hz2 - hz) * t / len;                                // a sweep
    if (kind == 3) f = std::fmod(t, 0.5) < 0.25 ? hz : hz2;                      // two-tone alarm
    phase += 2 * kPi * f / kRate;
    const double gate = kind == 2 ? (std::fmod(t, 0.3) < 0.15 ? 1.0 : 0.0) : 1.0;  // beeps
    x[i] = gate * (std::sin(phase) + (kind == 3 ? 0.3 * std::sin(3 * phase) : 0.0));
  }
  return lowpass(x, 0.9);
}

Signal clap(Gen& g) {
  Signal out;
  const int claps = g.pick(3, 12);
  const double period = g.uniform(0.12, 0.5);
  for (int c = 0; c < claps; ++c) {
    Signal x = noise(g, 0.06);
    Signal body = resonate(x, g.uniform(800, 1600), 1200);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = (body[i] + 0.5 * x[i]) * std::exp(-static_cast<double>(i) / kRate / 0.012);
    add_at(out, highpass(x, 0.05), samples_of(c * period + g.uniform(0, 0.03)));
  }
  return out;
}

// Harmonics under a syllable envelope, as the synthetic session's visitors "speak".
Signal buzz_voice(double pitch, double syllables_hz, double seconds, double phase0) {
  Signal x(samples_of(seconds));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) / kRate;
    const double syllable = 0.5 - 0.5 * std::cos(2 * kPi * syllables_hz * t + phase0);
    const double edge = std::min({1.0, t / 0.05, (seconds - t) / 0.05});
    double s = 0;
    for (int k = 1; k <= 12; ++k) {
      const double f = k * pitch * (1 + 0.03 * std::sin(2 * kPi * 3 * t));
      const double formant = std::exp(-std::pow((f - 700) / 400, 2)) + 0.5 * std::exp(-std::pow((f - 1500) / 500, 2));
      s += (0.2 + formant) / k * std::sin(2 * kPi * f * t);
    }
    x[i] = s * syllable * edge;
  }
  return x;
}

Signal buzz(Gen& g) { return buzz_voice(g.uniform(90, 260), g.uniform(3, 5), g.uniform(0.8, 2.0), 0); }

// Chatter of a crowd far off: many buzzing voices with their own pitch and rhythm, and murmur.
Signal babble(Gen& g) {
  const double len = g.uniform(1.5, 3.0);
  Signal out(samples_of(len), 0.0);
  const int voices = g.pick(4, 8);
  for (int v = 0; v < voices; ++v)
    add_at(out, buzz_voice(g.uniform(90, 280), g.uniform(2.5, 6), len, g.uniform(0, 2 * kPi)), 0, g.uniform(0.4, 1.0));
  Signal murmur = lowpass(noise(g, len), 0.15);
  add_at(out, murmur, 0, 0.5);
  return out;
}

std::vector<std::int16_t> finish(Gen& g, const Signal& x) {
  double peak = 1e-9;
  for (double v : x) peak = std::max(peak, std::abs(v));
  const double gain = std::pow(10.0, g.uniform(-20, -6) / 20) * 32767 / peak;  // peak -20 .. -6 dBFS
  const std::size_t before = samples_of(0.6), after = samples_of(0.8);
  std::vector<std::int16_t> out(before + x.size() + after);
  for (std::size_t i = 0; i < out.size(); ++i) {
    double s = 30 * g.gauss();  // room noise, as in the recorded session
    if (i >= before && i < before + x.size()) s += gain * x[i - before];
    out[i] = static_cast<std::int16_t>(std::clamp(s, -32768.0, 32767.0));
  }
  return out;
}

}  // namespace

std::vector<NonSpeech> non_speech_sounds(int per_kind) {
  struct Kind {
    const char* name;
    Signal (*make)(Gen&);
  };
  const Kind kinds[] = {{"cough", cough}, {"door", door}, {"music", music}, {"tone", tone},
                        {"clap", clap},   {"babble", babble}, {"buzz", buzz}};
  std::vector<NonSpeech> out;
  unsigned seed = 1;
  for (auto& k : kinds) {
    for (int i = 0; i < per_kind; ++i) {
      Gen g{std::mt19937(seed++)};
      Signal x = k.make(g);
      out.push_back({k.name, std::string(k.name) + " " + std::to_string(i + 1), finish(g, x)});
    }
  }
  return out;
}

}  // namespace dubravka::asr::testing
