#pragma once
// Private to the word-timing sources (timing_*.cpp): letters of UTF-8 text, feature hashing, the weights
// file format (int16 tensors with a scale each), the activations and the network's output unit.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "dubravka/realizer/speech/word_timing.hpp"
#include "utf8.hpp"

namespace dubravka::realizer::speech::timing_detail {

// Code points of a UTF-8 string (stray bytes as themselves).
inline std::vector<std::uint32_t> code_points(std::string_view s) {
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

inline std::uint32_t lower_cp(std::uint32_t c) {
  if (c < 128) return static_cast<std::uint32_t>(std::tolower(static_cast<int>(c)));
  if (c >= 0xC0 && c <= 0xDE && c != 0xD7) return c + 32;            // Latin-1
  if (c >= 0x100 && c <= 0x17F && (c % 2 == 0) && c != 0x138) return c + 1;  // Latin Extended-A (č ć š ž đ)
  return c;
}

inline bool is_alnum_cp(std::uint32_t c) { return c >= 128 || std::isalnum(static_cast<int>(c)); }
inline bool is_vowel_cp(std::uint32_t c) {
  c = lower_cp(c);
  return c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u' || c == 'y';
}

// A phoneme mnemonic without its stress marks ("aI"), hashed: TimingNetwork::Phoneme::code.
inline std::uint32_t phoneme_code(std::string_view m) {
  std::uint32_t h = 2166136261u;
  for (char k : m) h = (h ^ static_cast<unsigned char>(k)) * 16777619u;
  return h;
}
inline bool is_vowel_mnemonic(std::string_view m) { return !m.empty() && std::string_view("aeiouAEIOUV03@").find(m.front()) != std::string_view::npos; }

inline std::uint32_t hash_ngram(const std::uint32_t* p, int n, std::uint32_t salt) {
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

// 5: 16384 buckets, a direct path per bucket, 60 dense features, phonemes read in context with espeak's
// pauses inside clauses, read sentence by sentence; a clause's rhyme and the sound after its pause
// 6: the same layout trained on onsets measured each from a fresh espeak-ng state (measure_process.cpp);
// thesis 2: likewise.
// 7: v6's inputs and espeak-ng's measured lengths on a clause's last word (8 more dense features), the
// lengths table after the weights. v6 files are still read (their networks without those inputs).
// 8: v6's inputs, a flags word (bit 0: a clause's last word reads its identity inputs) and one or more
// networks (TrainOptions::members, their outputs averaged). v6 and v7 files are still read.
inline constexpr char kMagicOurs[8] = {'D', 'B', 'V', 'T', 'N', 'E', 'T', '8'};
inline constexpr char kMagicOursV7[8] = {'D', 'B', 'V', 'T', 'N', 'E', 'T', '7'};
inline constexpr char kMagicOursV6[8] = {'D', 'B', 'V', 'T', 'N', 'E', 'T', '6'};
inline constexpr char kMagicThesis[8] = {'D', 'B', 'V', 'T', 'H', 'S', 'S', '2'};

inline bool open_writer(Writer& w, const std::filesystem::path& file, const char (&magic)[8], std::string* error) {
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

// `also`: earlier versions that are still read; the version found goes to `version`.
inline bool open_reader(Reader& r, const std::filesystem::path& file, const char (&magic)[8], std::string* error,
                        std::string_view also = {}, char* version = nullptr) {
  r.in.open(file, std::ios::binary);
  if (!r.in) {
    if (error) *error = "cannot read " + file.string();
    return false;
  }
  char m[8] = {};
  r.in.read(m, 8);
  if (version) *version = m[7];
  if (r.in && std::memcmp(m, magic, 7) == 0 && m[7] != magic[7] && also.find(m[7]) != std::string_view::npos) return true;
  if (r.in && std::memcmp(m, magic, 7) == 0 && m[7] != magic[7]) {
    if (error) *error = file.string() + ": word-timing weights of another version (version " + m[7] + ", expected " + magic[7] + "); run 'dubravka speech train-timing'";
    return false;
  }
  if (!r.in || std::memcmp(m, magic, 8) != 0) {
    if (error) *error = file.string() + " is not a word-timing weights file";
    return false;
  }
  return true;
}

inline float relu(float x) { return x > 0 ? x : 0; }
inline float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }

inline constexpr float kOutScale = 10.0f;  // the network works in tenths of a second

}  // namespace dubravka::realizer::speech::timing_detail
