#pragma once
// Audio in and out: WAV files (libsndfile), playback through PortAudio, and a clock that follows the
// sound card so that lips and gestures never drift from the sound.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "dubravka/core/clock.hpp"

namespace dubravka::realizer::speech {

struct AudioBuffer {
  int sample_rate = 22050;
  std::vector<std::int16_t> samples;  // mono
  double duration() const { return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0; }
};

// 16-bit mono PCM WAV.
bool write_wav(const std::filesystem::path& file, const AudioBuffer& audio, std::string* error = nullptr);
// Any format libsndfile reads, mixed down to mono 16 bit. nullopt (and `error`) when unreadable.
std::optional<AudioBuffer> read_wav(const std::filesystem::path& file, std::string* error = nullptr);
// Band-limited (windowed-sinc) resampling.
AudioBuffer resample(const AudioBuffer& in, int rate);

// Plays mono 16-bit audio through PortAudio. A missing or unknown device is not an error: open()
// returns false with a clear warning, and play() then drops the audio (the agent goes on silently).
class AudioOutput {
 public:
  struct Options {
    std::string device;       // "" default device; a number: device index; else a part of its name
    int sample_rate = 22050;
    double latency = 0.05;    // seconds asked of the device
  };
  explicit AudioOutput(Options options);
  AudioOutput() : AudioOutput(Options{}) {}
  ~AudioOutput();
  AudioOutput(const AudioOutput&) = delete;
  AudioOutput& operator=(const AudioOutput&) = delete;

  bool open(std::string* warning = nullptr);
  bool ok() const { return stream_ != nullptr; }
  const std::string& warning() const { return warning_; }
  void play(const std::int16_t* samples, std::size_t count);  // queued after what is playing
  void stop();                                                 // drops what is queued
  bool playing() const;
  // Seconds of audio the device has played since open() (0 without a device).
  double position() const;

  static std::vector<std::string> devices();  // "index: name (channels)"

  // Called by the device thread: fills `frames` samples (silence after the queue).
  void fill(std::int16_t* out, unsigned long frames);

 private:
  Options options_;
  void* stream_ = nullptr;
  std::string warning_;
  mutable std::mutex mutex_;
  std::vector<std::int16_t> queue_;
  std::size_t read_ = 0;
  std::atomic<std::uint64_t> played_{0};
  bool initialised_ = false;
};

// The realizer's clock while audio plays: now() is the base clock, pulled onto the audio position
// whenever a position source says where the sound is (the time the sample being heard was meant to be
// heard). It never goes backwards; without audio it runs with the base clock and any drift it learned.
class AudioLockedClock final : public Clock {
 public:
  using Position = std::function<std::optional<TimePoint>()>;
  explicit AudioLockedClock(Clock& base);
  void set_position_source(Position source);
  TimePoint now() const override;
  bool sleep_until(TimePoint t) override;
  void interrupt() override { base_.interrupt(); }
  Duration drift() const;

 private:
  Clock& base_;
  mutable std::mutex mutex_;
  Position source_;
  mutable Duration offset_{0};
  mutable TimePoint last_{};
};

}  // namespace dubravka::realizer::speech
