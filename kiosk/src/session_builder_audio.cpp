// The two microphone tracks of a built session: each visitor's lines (espeak-ng or a shared real
// recording) at the visitor's place, reaching the other microphone later and quieter, room noise, and
// the room's non-speech sounds. Every source is placed in the room and heard by each microphone with
// the level and delay its distance gives, so crosstalk follows from where people stand.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <sndfile.h>

#include "dubravka/core/sound_file.hpp"
#include "dubravka/realizer/speech/audio.hpp"
#include "dubravka/realizer/speech/tts.hpp"
#include "session_builder_parts.hpp"

namespace dubravka::kiosk::builder {
namespace {

using scenario::Scenario;
constexpr int kRate = kSessionSampleRate;
constexpr double kPi = std::numbers::pi;
constexpr double kSpeechRms = 0.08;    // a voice at its own microphone (about -22 dBFS)
constexpr double kOffAxisDb = -4;      // a headset microphone hears sources other than its own user less
constexpr double kRefDistance = 0.3;   // metres from mouth to its own microphone

using Track = std::vector<double>;

glm::vec2 mic_position(const std::string& area) { return scenario::stand_point(area) + glm::vec2(0.0f, 0.3f); }

void add(Track& track, const std::vector<double>& sound, double at_s, double gain) {
  const auto first = static_cast<std::int64_t>(std::llround(at_s * kRate));
  for (std::size_t i = 0; i < sound.size(); ++i) {
    const std::int64_t n = first + static_cast<std::int64_t>(i);
    if (n >= 0 && n < static_cast<std::int64_t>(track.size())) track[static_cast<std::size_t>(n)] += gain * sound[i];
  }
}

// A source at `where` heard by both microphones: level falls with distance, sound travels at 343 m/s;
// the farther microphone also hears it a little duller (one-pole low-pass).
void place_source(Track& left, Track& right, const std::vector<double>& sound, double at_s, glm::vec2 where,
                  const std::string& own_area) {
  std::vector<double> dull(sound.size());
  double y = 0;
  for (std::size_t i = 0; i < sound.size(); ++i) dull[i] = y += 0.45 * (sound[i] - y);
  for (const char* area : {"left", "right"}) {
    const double d = std::max(kRefDistance, static_cast<double>(glm::length(where - mic_position(area))));
    double gain = kRefDistance / d;
    if (own_area != area) gain *= std::pow(10.0, kOffAxisDb / 20);
    const bool near = d <= kRefDistance * 1.5;
    add(std::string(area) == "left" ? left : right, near ? sound : dull, at_s + d / 343.0, gain);
  }
}

std::vector<double> to_doubles(const std::vector<std::int16_t>& s) {
  std::vector<double> out(s.size());
  std::transform(s.begin(), s.end(), out.begin(), [](std::int16_t v) { return v / 32768.0; });
  return out;
}

// Trims silence at both ends (so a line's time is where its voice is) and scales it to speech level.
std::vector<double> level(std::vector<double> v, double gain_db) {
  auto loud = [](double x) { return std::abs(x) > 0.01; };
  auto b = std::find_if(v.begin(), v.end(), loud);
  auto e = std::find_if(v.rbegin(), v.rend(), loud).base();
  if (b >= e) return {};
  std::vector<double> out(b, e);
  double sum = 0;
  for (double x : out) sum += x * x;
  const double rms = std::sqrt(sum / static_cast<double>(out.size()));
  const double k = kSpeechRms / std::max(rms, 1e-6) * std::pow(10.0, gain_db / 20);
  for (double& x : out) x *= k;
  return out;
}

std::vector<double> speak(const scenario::Line& l, const std::filesystem::path& scenario_file) {
  realizer::speech::AudioBuffer buf;
  if (!l.recording.empty()) {
    // A cut-off recording would be read as far as it goes and the line silently shortened.
    SF_INFO info{};
    if (SNDFILE* sf = sf_open(l.recording.c_str(), SFM_READ, &info)) {
      const bool cut_off = sound_file_cut_off(sf);
      sf_close(sf);
      if (cut_off)
        throw InputError(Diagnostic{scenario_file, l.line, 0,
                                    "cannot use " + l.recording.string() + ": truncated (the header promises more data than the file holds)"});
    }
    std::string error;
    auto read = realizer::speech::read_wav(l.recording, &error);
    if (!read) throw InputError(Diagnostic{scenario_file, l.line, 0, "cannot read " + l.recording.string() + ": " + error});
    buf = *read;
  } else {
    auto& tts = realizer::speech::Tts::instance();
    if (!tts.available()) throw std::runtime_error("espeak-ng is not available: " + tts.init_error());
    realizer::speech::Voice voice;
    voice.name = l.voice;
    voice.rate = l.rate;
    voice.pitch = l.pitch;
    if (!tts.has_voice(l.voice)) throw InputError(Diagnostic{scenario_file, l.line, 0, "espeak-ng has no voice '" + l.voice + "'"});
    auto syn = tts.say(l.text, voice);
    buf.sample_rate = syn.sample_rate;
    buf.samples = std::move(syn.samples);
  }
  if (buf.sample_rate != kRate) buf = realizer::speech::resample(buf, kRate);
  return level(to_doubles(buf.samples), l.gain_db);
}

// Non-speech sounds, made from the seed alone.
std::vector<double> make_sound(const scenario::Sound& snd, cv::RNG& rng) {
  const auto n = static_cast<std::size_t>(snd.duration * kRate);
  std::vector<double> out(n, 0.0);
  const double peak = std::pow(10.0, snd.level_db / 20);
  if (snd.kind == "tone") {
    for (std::size_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / kRate;
      const double edge = std::min({1.0, t / 0.01, (snd.duration - t) / 0.01});
      out[i] = peak * edge * std::sin(2 * kPi * snd.frequency * t);
    }
  } else if (snd.kind == "cough") {
    // Two or three bursts: a glottal onset and a band of breath noise that dies away.
    const int bursts = snd.duration > 0.8 ? 3 : 2;
    double lp = 0, lf = 0;
    for (int b = 0; b < bursts; ++b) {
      const double start = b * snd.duration / bursts;
      const double f0 = 140 + 20 * rng.uniform(0.0, 1.0);
      for (std::size_t i = static_cast<std::size_t>(start * kRate); i < n; ++i) {
        const double t = static_cast<double>(i) / kRate - start;
        if (t > 0.3) break;
        const double env = (1 - std::exp(-t / 0.004)) * std::exp(-t / 0.07);
        const double noise = rng.gaussian(1.0);
        lp += 0.35 * (noise - lp);  // breath noise band: low-passed, its rumble taken out
        lf += 0.02 * (lp - lf);
        const double voiced = t < 0.05 ? 0.5 * std::sin(2 * kPi * f0 * t) * std::sin(2 * kPi * 2 * f0 * t) : 0;
        out[i] += peak * env * (0.8 * (lp - lf) + voiced);
      }
    }
  } else if (snd.kind == "door") {
    // A creaking hinge, then the door shuts: a low thump and a click.
    const double creak = snd.duration * 0.6;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / kRate;
      if (t < creak) {
        const double f = 220 - 80 * t / creak + 15 * std::sin(2 * kPi * 7 * t);
        const double phase = std::fmod(t * f, 1.0);
        out[i] = 0.25 * peak * (2 * phase - 1) * std::sin(kPi * t / creak) * (0.7 + 0.3 * rng.uniform(0.0, 1.0));
      } else {
        const double u = t - creak;
        out[i] = peak * std::exp(-u / 0.08) * (std::sin(2 * kPi * 55 * u) + 0.5 * std::sin(2 * kPi * 110 * u)) +
                 (u < 0.01 ? 0.6 * peak * rng.gaussian(1.0) * (1 - u / 0.01) : 0);
      }
    }
  } else {  // music: a little tune from a radio in the next room, two notes a second over a chord
    static const double tune[] = {0, 4, 7, 12, 11, 7, 4, 2, 0, 5, 9, 7};
    for (std::size_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / kRate;
      const int note = static_cast<int>(t * 2);
      const double nt = t - note / 2.0;
      const double f = 392 * std::pow(2.0, tune[note % 12] / 12);
      const double env = std::min(1.0, nt / 0.02) * std::exp(-nt / 0.35);
      double s = 0;
      for (int k = 1; k <= 3; ++k) s += std::sin(2 * kPi * k * f * t) / k;
      const double chord = 0.3 * (std::sin(2 * kPi * 196 * t) + std::sin(2 * kPi * 247 * t) + std::sin(2 * kPi * 294 * t)) / 3;
      const double fade = std::min({1.0, t / 0.3, (snd.duration - t) / 0.3});
      out[i] = peak * fade * (0.6 * env * s + chord);
    }
  }
  return out;
}

glm::vec2 sound_position(const scenario::Sound& snd) {
  if (snd.near == "door") return {0.0f, -4.0f};
  return scenario::stand_point(snd.near) + glm::vec2(0.0f, -0.1f);
}

// Room noise: a soft rumble (ventilation) shared by both microphones plus each one's own hiss.
void room_noise(Track& left, Track& right, const Scenario& s, cv::RNG& rng) {
  const double rms = std::pow(10.0, s.room_noise_db / 20);
  double rumble = 0, hiss_l = 0, hiss_r = 0;
  for (std::size_t i = 0; i < left.size(); ++i) {
    rumble += 0.02 * (rng.gaussian(1.0) - rumble);
    hiss_l += 0.5 * (rng.gaussian(1.0) - hiss_l);
    hiss_r += 0.5 * (rng.gaussian(1.0) - hiss_r);
    left[i] += rms * (4.0 * rumble + 0.8 * hiss_l);
    right[i] += rms * (4.0 * rumble + 0.8 * hiss_r);
  }
}

void write_wav(const std::filesystem::path& file, const Track& track) {
  std::vector<short> pcm(track.size());
  std::transform(track.begin(), track.end(), pcm.begin(),
                 [](double x) { return static_cast<short>(std::lround(std::clamp(x * 32767.0, -32768.0, 32767.0))); });
  SF_INFO info{};
  info.samplerate = kRate;
  info.channels = 1;
  // IMA ADPCM: a quarter of 16-bit PCM's size (the sessions are committed), read by libsndfile like PCM.
  info.format = SF_FORMAT_WAV | SF_FORMAT_IMA_ADPCM;
  SNDFILE* sf = sf_open(file.c_str(), SFM_WRITE, &info);
  if (!sf) throw std::runtime_error("cannot write " + file.string() + ": " + sf_strerror(nullptr));
  sf_write_short(sf, pcm.data(), static_cast<sf_count_t>(pcm.size()));
  sf_close(sf);
}

}  // namespace

std::vector<SpokenLine> write_microphones(const Scenario& s, const std::filesystem::path& dir) {
  const auto n = static_cast<std::size_t>(std::llround(s.duration * kRate));
  Track left(n, 0.0), right(n, 0.0);
  std::vector<SpokenLine> lines;
  for (const auto& v : s.visitors) {
    for (const auto& l : v.lines) {
      const auto voice = speak(l, s.file);
      auto where = place(s, v, l.at);
      if (!where) throw InputError(Diagnostic{s.file, l.line, 0, "visitor '" + v.id + "' is not there at " + std::to_string(l.at) + " s"});
      const bool in_area = v.role == scenario::Role::User || (v.role == scenario::Role::Observer && v.join >= 0 && l.at > v.join);
      place_source(left, right, voice, l.at, where->feet, in_area ? v.area : "");
      lines.push_back({v.id, in_area ? v.area : "", l.at, l.at + static_cast<double>(voice.size()) / kRate,
                       l.text.empty() ? l.recording.filename().string() : l.text});
    }
  }
  cv::RNG rng(s.seed * 7919 + 1);
  for (const auto& snd : s.sounds) place_source(left, right, make_sound(snd, rng), snd.at, sound_position(snd), snd.near);
  room_noise(left, right, s, rng);
  write_wav(dir / "mic_left.wav", left);
  write_wav(dir / "mic_right.wav", right);
  return lines;
}

}  // namespace dubravka::kiosk::builder
