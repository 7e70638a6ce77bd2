#include "dubravka/realizer/speech/audio.hpp"

#include <portaudio.h>
#include <sndfile.h>
#include <unistd.h>
#include <fcntl.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace dubravka::realizer::speech {

bool write_wav(const std::filesystem::path& file, const AudioBuffer& audio, std::string* error) {
  SF_INFO info{};
  info.samplerate = audio.sample_rate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open(file.c_str(), SFM_WRITE, &info);
  if (!f) {
    if (error) *error = "cannot write " + file.string() + ": " + sf_strerror(nullptr);
    return false;
  }
  sf_count_t n = sf_write_short(f, audio.samples.data(), static_cast<sf_count_t>(audio.samples.size()));
  sf_close(f);
  if (n != static_cast<sf_count_t>(audio.samples.size())) {
    if (error) *error = "short write to " + file.string();
    return false;
  }
  return true;
}

std::optional<AudioBuffer> read_wav(const std::filesystem::path& file, std::string* error) {
  SF_INFO info{};
  SNDFILE* f = sf_open(file.c_str(), SFM_READ, &info);
  if (!f) {
    if (error) *error = "cannot read audio file " + file.string() + ": " + sf_strerror(nullptr);
    return std::nullopt;
  }
  if (info.channels < 1 || info.samplerate < 1000 || info.frames < 0 || info.frames > (sf_count_t{1} << 31)) {
    sf_close(f);
    if (error) *error = "audio file " + file.string() + " has no usable audio";
    return std::nullopt;
  }
  std::vector<float> interleaved(static_cast<std::size_t>(info.frames) * static_cast<std::size_t>(info.channels));
  sf_count_t got = sf_readf_float(f, interleaved.data(), info.frames);
  sf_close(f);
  AudioBuffer out;
  out.sample_rate = info.samplerate;
  out.samples.resize(static_cast<std::size_t>(std::max<sf_count_t>(got, 0)));
  for (std::size_t i = 0; i < out.samples.size(); ++i) {
    float sum = 0;
    for (int c = 0; c < info.channels; ++c) sum += interleaved[i * static_cast<std::size_t>(info.channels) + static_cast<std::size_t>(c)];
    out.samples[i] = static_cast<std::int16_t>(std::lround(std::clamp(sum / info.channels, -1.0f, 1.0f) * 32767));
  }
  return out;
}

AudioBuffer resample(const AudioBuffer& in, int rate) {
  if (rate == in.sample_rate || in.sample_rate <= 0 || rate <= 0) return in;
  AudioBuffer out;
  out.sample_rate = rate;
  const double ratio = static_cast<double>(rate) / in.sample_rate;
  const double cutoff = std::min(1.0, ratio) * 0.95;
  constexpr int kHalf = 16;
  auto n = static_cast<std::size_t>(static_cast<double>(in.samples.size()) * ratio);
  out.samples.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double x = static_cast<double>(i) / ratio;
    auto c = static_cast<long>(std::floor(x));
    double sum = 0, wsum = 0;
    for (long k = c - kHalf + 1; k <= c + kHalf; ++k) {
      if (k < 0 || k >= static_cast<long>(in.samples.size())) continue;
      double d = x - static_cast<double>(k);
      double arg = 3.14159265358979 * d * cutoff;
      double sinc = std::fabs(arg) < 1e-9 ? 1.0 : std::sin(arg) / arg;
      double window = 0.5 * (1 + std::cos(3.14159265358979 * d / kHalf));
      double w = sinc * window;
      sum += w * in.samples[static_cast<std::size_t>(k)];
      wsum += w;
    }
    double v = wsum != 0 ? sum / wsum : 0;
    out.samples[i] = static_cast<std::int16_t>(std::clamp(std::lround(v), -32768L, 32767L));
  }
  return out;
}

namespace {

// PortAudio's ALSA back end prints pages of configuration errors on a machine without a sound card;
// they say nothing the warning does not, so stderr is muted around the calls that make them.
struct QuietStderr {
  int saved = -1;
  QuietStderr() {
    std::fflush(stderr);
    saved = dup(2);
    int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      dup2(null, 2);
      close(null);
    }
  }
  ~QuietStderr() {
    if (saved >= 0) {
      std::fflush(stderr);
      dup2(saved, 2);
      close(saved);
    }
  }
};

}  // namespace

namespace {
int device_callback(const void*, void* out, unsigned long frames, const PaStreamCallbackTimeInfo*, PaStreamCallbackFlags, void* self) {
  static_cast<AudioOutput*>(self)->fill(static_cast<std::int16_t*>(out), frames);
  return paContinue;
}
}  // namespace

AudioOutput::AudioOutput(Options options) : options_(std::move(options)) {}

AudioOutput::~AudioOutput() {
  if (stream_) {
    Pa_StopStream(stream_);
    Pa_CloseStream(stream_);
    stream_ = nullptr;
  }
  if (initialised_) Pa_Terminate();
}

std::vector<std::string> AudioOutput::devices() {
  std::vector<std::string> out;
  PaError err;
  {
    QuietStderr quiet;
    err = Pa_Initialize();
  }
  if (err != paNoError) return out;
  for (int i = 0; i < Pa_GetDeviceCount(); ++i) {
    const PaDeviceInfo* d = Pa_GetDeviceInfo(i);
    if (d && d->maxOutputChannels > 0) out.push_back(std::to_string(i) + ": " + d->name + " (" + std::to_string(d->maxOutputChannels) + " channels)");
  }
  Pa_Terminate();
  return out;
}

bool AudioOutput::open(std::string* warning) {
  auto fail = [&](const std::string& why) {
    warning_ = "no audio output (" + why + "): the agent goes on silently";
    if (warning) *warning = warning_;
    return false;
  };
  if (stream_) return true;
  PaError err;
  {
    QuietStderr quiet;
    err = initialised_ ? paNoError : Pa_Initialize();
  }
  if (err != paNoError) return fail(std::string("PortAudio: ") + Pa_GetErrorText(err));
  initialised_ = true;
  int count = Pa_GetDeviceCount();
  PaDeviceIndex device = paNoDevice;
  if (options_.device.empty()) {
    device = Pa_GetDefaultOutputDevice();
  } else if (std::all_of(options_.device.begin(), options_.device.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
    int index = std::atoi(options_.device.c_str());
    if (index >= count) return fail("device index " + options_.device + " does not exist; " + std::to_string(count) + " devices");
    device = index;
  } else {
    for (int i = 0; i < count; ++i) {
      const PaDeviceInfo* d = Pa_GetDeviceInfo(i);
      if (d && d->maxOutputChannels > 0 && std::strstr(d->name, options_.device.c_str())) {
        device = i;
        break;
      }
    }
    if (device == paNoDevice) return fail("no output device named '" + options_.device + "'");
  }
  if (device == paNoDevice || count <= 0) return fail("no sound device found");
  const PaDeviceInfo* info = Pa_GetDeviceInfo(device);
  if (!info || info->maxOutputChannels < 1) return fail("device " + std::to_string(device) + " has no output channels");
  PaStreamParameters p{};
  p.device = device;
  p.channelCount = 1;
  p.sampleFormat = paInt16;
  p.suggestedLatency = std::max(options_.latency, info->defaultLowOutputLatency);
  {
    QuietStderr quiet;
    err = Pa_OpenStream(&stream_, nullptr, &p, options_.sample_rate, paFramesPerBufferUnspecified, paNoFlag, &device_callback, this);
    if (err == paNoError) err = Pa_StartStream(stream_);
  }
  if (err != paNoError) {
    if (stream_) Pa_CloseStream(stream_);
    stream_ = nullptr;
    return fail(std::string("cannot open '") + info->name + "': " + Pa_GetErrorText(err));
  }
  return true;
}

void AudioOutput::fill(std::int16_t* dst, unsigned long frames) {
  AudioOutput* me = this;
  std::lock_guard lock(me->mutex_);
  std::size_t have = me->queue_.size() - me->read_;
  std::size_t n = std::min<std::size_t>(have, frames);
  std::memcpy(dst, me->queue_.data() + me->read_, n * sizeof(std::int16_t));
  std::fill(dst + n, dst + frames, std::int16_t{0});
  me->read_ += n;
  if (me->read_ == me->queue_.size()) me->queue_.clear(), me->read_ = 0;
  me->played_ += frames;
}

void AudioOutput::play(const std::int16_t* samples, std::size_t count) {
  if (!stream_ || !samples) return;
  std::lock_guard lock(mutex_);
  queue_.insert(queue_.end(), samples, samples + count);
}

void AudioOutput::stop() {
  std::lock_guard lock(mutex_);
  queue_.clear();
  read_ = 0;
}

bool AudioOutput::playing() const {
  std::lock_guard lock(mutex_);
  return stream_ && read_ < queue_.size();
}

double AudioOutput::position() const { return static_cast<double>(played_.load()) / options_.sample_rate; }

AudioLockedClock::AudioLockedClock(Clock& base) : base_(base) {}

void AudioLockedClock::set_position_source(Position source) {
  std::lock_guard lock(mutex_);
  source_ = std::move(source);
}

TimePoint AudioLockedClock::now() const {
  std::lock_guard lock(mutex_);
  TimePoint base = base_.now();
  if (source_) {
    if (std::optional<TimePoint> heard = source_()) offset_ = *heard - base;  // follow the sound
  }
  TimePoint t = base + offset_;
  if (t < last_) t = last_;  // never backwards
  last_ = t;
  return t;
}

bool AudioLockedClock::sleep_until(TimePoint t) {
  Duration off;
  {
    std::lock_guard lock(mutex_);
    off = offset_;
  }
  return base_.sleep_until(t - off);
}

Duration AudioLockedClock::drift() const {
  std::lock_guard lock(mutex_);
  return offset_;
}

}  // namespace dubravka::realizer::speech
