#pragma once
// Where microphone audio comes from, behind one interface: PortAudio capture (portaudio_source.hpp),
// WAV files (here) and recorded sessions (session_source.hpp). Every source delivers 16 kHz mono
// blocks stamped with the time their first sample was captured.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dubravka/asr/audio.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/time.hpp"

namespace dubravka::asr {

struct AudioChunk {
  TimePoint time;                    // capture time of samples[0]
  std::int64_t first_sample = 0;     // index of samples[0] in the source's stream
  std::vector<std::int16_t> samples; // 16 kHz mono
};

// A source cannot deliver (missing device, unreadable file, device gone): the message says why.
class SourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SourceSpec {
  std::string microphone;
  std::string area;
};

class AudioSource {
 public:
  virtual ~AudioSource() = default;
  const std::string& microphone() const { return spec_.microphone; }  // id: messages come from "mic.<id>"
  const std::string& area() const { return spec_.area; }              // the user area it serves
  // Live sources (devices) are retried after a failure; files and recordings are not.
  bool live() const { return live_; }
  virtual void open() = 0;                    // throws SourceError
  virtual std::optional<AudioChunk> read() = 0;  // nullopt at the end; throws SourceError
  virtual void close() = 0;

 protected:
  AudioSource(SourceSpec spec, bool live) : spec_(std::move(spec)), live_(live) {}
  SourceSpec spec_;

 private:
  bool live_;
};

// A WAV file (any rate or channel count: mixed or one channel picked, resampled to 16 kHz).
class WavSource final : public AudioSource {
 public:
  WavSource(std::filesystem::path file, SourceSpec spec, TimePoint start = TimePoint{}, int channel = -1,
            Duration block = std::chrono::milliseconds(20));
  void open() override;
  std::optional<AudioChunk> read() override;
  void close() override;

 private:
  std::filesystem::path file_;
  TimePoint start_;
  int channel_;
  std::size_t block_;
  PcmAudio audio_;
  std::size_t pos_ = 0;
  bool open_ = false;
};

// A WAV file standing in for a microphone (no sound card, soak tests, fault injection): a live source
// whose blocks arrive in real time on `clock` (each when its last sample is due, counted from the
// first open) and are stamped with that clock's time; `loop` starts the file again at its end. A
// missing or unreadable file fails like an absent device and is retried.
class FileDeviceSource final : public AudioSource {
 public:
  FileDeviceSource(std::filesystem::path file, SourceSpec spec, Clock& clock, int channel = -1, bool loop = false,
                   Duration block = std::chrono::milliseconds(20));
  void open() override;
  std::optional<AudioChunk> read() override;
  void close() override;
  std::string describe() const;

 private:
  std::filesystem::path file_;
  Clock& clock_;
  int channel_;
  bool loop_;
  std::size_t block_;
  PcmAudio audio_;
  std::size_t pos_ = 0;
  std::int64_t served_ = 0;  // samples delivered since the first open (the stream goes on across loops)
  std::optional<TimePoint> paced_from_;
  bool open_ = false;
};

// Samples in memory (tests, benchmarks), optionally failing after `fail_after` samples as a device
// that dies mid-utterance would.
class MemorySource final : public AudioSource {
 public:
  MemorySource(std::vector<std::int16_t> samples, SourceSpec spec, TimePoint start = TimePoint{},
               Duration block = std::chrono::milliseconds(20), std::int64_t fail_after = -1, bool live = false);
  void open() override;
  std::optional<AudioChunk> read() override;
  void close() override {}
  int opens() const { return opens_; }
  // Deliver in real time on `clock`, as a device does (each block when its last sample is due).
  void pace_with(Clock& clock) { pace_ = &clock; }

 private:
  std::vector<std::int16_t> samples_;
  TimePoint start_;
  std::size_t block_;
  std::int64_t fail_after_;
  std::size_t pos_ = 0;
  int opens_ = 0;
  bool failed_ = false;
  Clock* pace_ = nullptr;
  std::optional<TimePoint> paced_from_;
};

}  // namespace dubravka::asr
