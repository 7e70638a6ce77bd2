#include "dubravka/asr/audio_source.hpp"

#include <algorithm>

#include "dubravka/core/diagnostic.hpp"

namespace dubravka::asr {
namespace {
std::size_t block_samples(Duration block) {
  const auto n = static_cast<std::int64_t>(to_seconds(block) * kSampleRate + 0.5);
  return static_cast<std::size_t>(std::clamp<std::int64_t>(n, 16, kSampleRate * 10));
}
TimePoint sample_time(TimePoint start, std::int64_t index) { return start + Duration(index * 1'000'000'000 / kSampleRate); }
}  // namespace

WavSource::WavSource(std::filesystem::path file, SourceSpec spec, TimePoint start, int channel, Duration block)
    : AudioSource(std::move(spec), false), file_(std::move(file)), start_(start), channel_(channel), block_(block_samples(block)) {}

void WavSource::open() {
  try {
    audio_ = load_wav(file_, channel_);
  } catch (const InputError& e) {
    throw SourceError(e.diagnostics().front().to_string());
  }
  pos_ = 0;
  open_ = true;
}

std::optional<AudioChunk> WavSource::read() {
  if (!open_) throw SourceError(file_.string() + ": not open");
  if (pos_ >= audio_.samples.size()) return std::nullopt;
  const std::size_t n = std::min(block_, audio_.samples.size() - pos_);
  AudioChunk c;
  c.first_sample = static_cast<std::int64_t>(pos_);
  c.time = sample_time(start_, c.first_sample);
  c.samples.assign(audio_.samples.begin() + static_cast<std::ptrdiff_t>(pos_), audio_.samples.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
  pos_ += n;
  return c;
}

void WavSource::close() {
  audio_ = {};
  open_ = false;
}

FileDeviceSource::FileDeviceSource(std::filesystem::path file, SourceSpec spec, Clock& clock, int channel, bool loop, Duration block)
    : AudioSource(std::move(spec), true), file_(std::move(file)), clock_(clock), channel_(channel), loop_(loop), block_(block_samples(block)) {}

std::string FileDeviceSource::describe() const {
  return "audio file " + file_.string() + " as a microphone" + (loop_ ? " (looping)" : "");
}

void FileDeviceSource::open() {
  try {
    audio_ = load_wav(file_, channel_);
  } catch (const InputError& e) {
    throw SourceError(e.diagnostics().front().to_string());
  }
  if (audio_.samples.empty()) throw SourceError(file_.string() + ": no samples");
  pos_ = 0;
  open_ = true;
  // A reopened device goes on in time from where it stopped: the gap is time without audio.
  if (paced_from_) served_ = std::max<std::int64_t>(served_, (clock_.now() - *paced_from_).count() * kSampleRate / 1'000'000'000);
}

std::optional<AudioChunk> FileDeviceSource::read() {
  if (!open_) throw SourceError(file_.string() + ": not open");
  if (pos_ >= audio_.samples.size()) {
    if (!loop_) return std::nullopt;
    pos_ = 0;
  }
  const std::size_t n = std::min(block_, audio_.samples.size() - pos_);
  if (!paced_from_) paced_from_ = clock_.now();
  // Delivered once its last sample has been "captured", as a sound card does.
  if (!clock_.sleep_until(sample_time(*paced_from_, served_ + static_cast<std::int64_t>(n)))) return std::nullopt;
  AudioChunk c;
  c.first_sample = served_;
  c.time = sample_time(*paced_from_, served_);
  c.samples.assign(audio_.samples.begin() + static_cast<std::ptrdiff_t>(pos_), audio_.samples.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
  pos_ += n;
  served_ += static_cast<std::int64_t>(n);
  return c;
}

void FileDeviceSource::close() {
  audio_ = {};
  open_ = false;
}

MemorySource::MemorySource(std::vector<std::int16_t> samples, SourceSpec spec, TimePoint start, Duration block, std::int64_t fail_after,
                           bool live)
    : AudioSource(std::move(spec), live), samples_(std::move(samples)), start_(start), block_(block_samples(block)), fail_after_(fail_after) {}

void MemorySource::open() {
  ++opens_;
  if (failed_ && live()) return;  // a device that came back: carries on where it was
}

std::optional<AudioChunk> MemorySource::read() {
  if (pos_ >= samples_.size()) return std::nullopt;
  if (fail_after_ >= 0 && !failed_ && static_cast<std::int64_t>(pos_) >= fail_after_) {
    failed_ = true;
    throw SourceError("device stopped delivering audio (simulated failure at sample " + std::to_string(pos_) + ")");
  }
  const std::size_t n = std::min(block_, samples_.size() - pos_);
  if (pace_) {
    if (!paced_from_) paced_from_ = pace_->now();
    pace_->sleep_until(sample_time(*paced_from_, static_cast<std::int64_t>(pos_ + n)));
  }
  AudioChunk c;
  c.first_sample = static_cast<std::int64_t>(pos_);
  c.time = sample_time(start_, c.first_sample);
  c.samples.assign(samples_.begin() + static_cast<std::ptrdiff_t>(pos_), samples_.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
  pos_ += n;
  return c;
}

}  // namespace dubravka::asr
