#include "recognizer_support.hpp"

#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>
#include <signal.h>
#include <unistd.h>

#include "dubravka/asr/recognizer.hpp"

namespace dubravka::asr::detail {

// Removes the score folders of recognizers whose process is gone (a crash skips the destructor): their
// names carry the process id. A kiosk that restarts after crashes would otherwise collect them.
void remove_stale_score_dirs(const std::filesystem::path& dir) {
  std::error_code ec;
  const std::string prefix = "dubravka-asr-";
  for (auto it = std::filesystem::directory_iterator(dir, ec); !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
    if (pid <= 0 || end == name.c_str() + prefix.size() || *end != '-') continue;  // not one of ours
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      std::filesystem::remove_all(it->path(), rm);
    }
  }
}

// A private folder for the phone loop's senone scores: in the temp folder ($TMPDIR), or, should that be
// missing or read-only (a locked-down kiosk), the user's runtime folder, /tmp, /dev/shm or /var/tmp.
std::filesystem::path make_score_dir() {
  std::vector<std::filesystem::path> candidates;
  std::error_code ec;
  if (auto tmp = std::filesystem::temp_directory_path(ec); !ec) candidates.push_back(tmp);
  if (const char* run = std::getenv("XDG_RUNTIME_DIR"); run && *run) candidates.push_back(run);
  for (const char* p : {"/tmp", "/dev/shm", "/var/tmp"}) candidates.push_back(p);
  std::string tried;
  for (const auto& dir : candidates) {
    std::string name = (dir / ("dubravka-asr-" + std::to_string(::getpid()) + "-XXXXXX")).string();
    if (mkdtemp(name.data())) {
      remove_stale_score_dirs(dir);
      return name;
    }
    tried += (tried.empty() ? "" : ", ") + dir.string() + " (" + std::strerror(errno) + ")";
  }
  throw ModelError("cannot create a folder for the senone scores in any of " + tried);
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

bool is_filler(const std::string& w) {
  return w.empty() || w[0] == '<' || w[0] == '[' || w[0] == '(' || w == "SIL" || w == "+SPN+" || w == "+NSN+" ||
         is_hesitation(base_word(w));
}

std::string base_word(std::string w) {
  if (auto p = w.find('('); p != std::string::npos && !w.empty() && w.back() == ')') w.resize(p);
  return w;
}

// The value that a `fraction` of `values` reach or exceed (the loudest 5 %: speech's peak level without a click).
double nth_loudest(std::vector<double> values, double fraction) {
  if (values.empty()) return -120.0;
  const auto k = static_cast<std::size_t>(fraction * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end(), std::greater<>());
  return values[k];
}

double logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// Digital silence (exact zeros: synthetic speech, padded or edited files) gives frames of zero
// energy whose log spectra throw the cepstral mean, and with it every frame's scores, far off.
// One least significant bit of triangular noise fixes that without changing real audio. The seed is
// fixed so that the same audio always decodes the same way (pocketsphinx's own -dither draws from
// one process-wide generator: a result would depend on what was decoded before, on any thread).
std::vector<std::int16_t> dithered(std::span<const std::int16_t> samples, double noise_floor) {
  std::vector<std::int16_t> out(samples.begin(), samples.end());
  std::minstd_rand rng(12345);
  // The sum of four uniform draws (near-Gaussian, the same on every platform) scaled to this
  // standard deviation; 0 keeps the old one-bit dither.
  const double scale = noise_floor * std::sqrt(3.0) / 2.0;
  for (auto& s : out) {
    int noise = 0;
    if (noise_floor > 0) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += 2.0 * (static_cast<double>(rng() - rng.min()) / static_cast<double>(rng.max() - rng.min())) - 1.0;
      noise = static_cast<int>(std::lround(sum * scale));
    } else {
      noise = static_cast<int>(rng() % 2) - static_cast<int>(rng() % 2);
    }
    s = static_cast<std::int16_t>(std::clamp(s + noise, -32768, 32767));
  }
  return out;
}

}  // namespace dubravka::asr::detail
