#pragma once
// PCM audio for the recognizer: 16 kHz mono 16-bit, read from any WAV libsndfile understands and
// resampled with libsamplerate when the file (or the device) runs at another rate.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

namespace dubravka::asr {

inline constexpr int kSampleRate = 16000;     // what voice activity and pocketsphinx work on
inline constexpr int kFrameSamples = 160;     // one 10 ms analysis frame

struct PcmAudio {
  int sample_rate = kSampleRate;
  std::vector<std::int16_t> samples;
  double seconds() const { return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0.0; }
};

// Reads a WAV file, keeps one channel (`channel` >= 0) or mixes them all (-1), and resamples to
// `target_rate`. Throws InputError naming the file and what is wrong with it (missing, not audio,
// truncated, no such channel, empty).
PcmAudio load_wav(const std::filesystem::path& path, int channel = -1, int target_rate = kSampleRate);
// Writes 16-bit PCM WAV. Throws InputError when the file cannot be written.
void save_wav(const std::filesystem::path& path, const PcmAudio& audio);

// Whole-buffer resampling (libsamplerate, best sinc quality).
std::vector<std::int16_t> resample(std::span<const std::int16_t> in, int from_rate, int to_rate);

// Streaming resampler for live capture: float or int16 blocks in, 16-bit blocks out.
class StreamResampler {
 public:
  StreamResampler(int from_rate, int to_rate);
  ~StreamResampler();
  StreamResampler(const StreamResampler&) = delete;
  StreamResampler& operator=(const StreamResampler&) = delete;
  std::vector<std::int16_t> process(std::span<const float> in);
  std::vector<std::int16_t> process(std::span<const std::int16_t> in);
  int from_rate() const { return from_; }
  int to_rate() const { return to_; }

 private:
  struct State;
  std::unique_ptr<State> state_;
  int from_, to_;
};

// Mean square of samples scaled to [-1, 1], in dB (full scale = 0 dB); -120 for silence.
double level_db(std::span<const std::int16_t> samples);

}  // namespace dubravka::asr
