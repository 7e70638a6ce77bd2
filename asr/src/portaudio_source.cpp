#include "dubravka/asr/portaudio_source.hpp"

#include <alsa/error.h>
#include <portaudio.h>

#include <algorithm>
#include <cctype>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>

#include <spdlog/spdlog.h>

namespace dubravka::asr {
namespace {

// ALSA prints its probing of absent hardware on stderr; its complaints reach us as PortAudio errors.
void quiet_alsa(const char*, int, const char*, int, const char*, ...) {}

std::mutex pa_mutex;
int pa_users = 0;

// Pa_Initialize with a reference count; false (and `error`) when PortAudio cannot start.
bool pa_acquire(std::string& error) {
  std::lock_guard lock(pa_mutex);
  if (pa_users == 0) {
    snd_lib_error_set_handler(quiet_alsa);
    const PaError err = Pa_Initialize();
    if (err != paNoError) {
      error = std::string("PortAudio cannot start: ") + Pa_GetErrorText(err);
      return false;
    }
  }
  ++pa_users;
  return true;
}

void pa_release() {
  std::lock_guard lock(pa_mutex);
  if (pa_users > 0 && --pa_users == 0) Pa_Terminate();
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<InputDevice> enumerate() {
  std::vector<InputDevice> out;
  const int n = Pa_GetDeviceCount();
  const PaDeviceIndex def = Pa_GetDefaultInputDevice();
  for (int i = 0; i < n; ++i) {
    const PaDeviceInfo* info = Pa_GetDeviceInfo(i);
    if (!info || info->maxInputChannels <= 0) continue;
    out.push_back({i, info->name ? info->name : "?", info->maxInputChannels, info->defaultSampleRate, i == def});
  }
  return out;
}

}  // namespace

std::vector<InputDevice> list_input_devices(std::string* error) {
  std::string err;
  if (!pa_acquire(err)) {
    if (error) *error = err;
    return {};
  }
  auto out = enumerate();
  pa_release();
  return out;
}

struct PortAudioSource::Device {
  int index = -1;
  std::string name;
  int channels = 1;
  double rate = kSampleRate;
  PaStream* stream = nullptr;
  std::mutex mutex;
  std::condition_variable ready;
  std::vector<std::deque<float>> queues;
  bool failed = false;
  std::string error;
  std::int64_t frames_in = 0;

  ~Device() {
    if (stream) {
      Pa_StopStream(stream);
      Pa_CloseStream(stream);
    }
    pa_release();
  }

  static int callback(const void* input, void*, unsigned long frames, const PaStreamCallbackTimeInfo*, PaStreamCallbackFlags, void* user) {
    auto* d = static_cast<Device*>(user);
    const auto* in = static_cast<const float*>(input);
    {
      std::lock_guard lock(d->mutex);
      for (unsigned long f = 0; f < frames; ++f)
        for (int c = 0; c < d->channels; ++c) {
          auto& q = d->queues[static_cast<std::size_t>(c)];
          q.push_back(in ? in[f * static_cast<unsigned long>(d->channels) + static_cast<unsigned long>(c)] : 0.0f);
          if (q.size() > static_cast<std::size_t>(d->rate * 10)) q.pop_front();  // nobody reads this channel
        }
      d->frames_in += static_cast<std::int64_t>(frames);
    }
    d->ready.notify_all();
    return paContinue;
  }
  static void finished(void* user) {
    auto* d = static_cast<Device*>(user);
    {
      std::lock_guard lock(d->mutex);
      d->failed = true;
      if (d->error.empty()) d->error = "the audio stream stopped";
    }
    d->ready.notify_all();
  }
};

namespace {
std::mutex registry_mutex;
std::map<int, std::weak_ptr<PortAudioSource::Device>> registry;
}  // namespace

PortAudioSource::PortAudioSource(SourceSpec spec, PortAudioOptions options, Clock& clock)
    : AudioSource(std::move(spec), true), options_(std::move(options)), clock_(clock) {}

PortAudioSource::~PortAudioSource() { close(); }

void PortAudioSource::open() {
  close();
  std::string err;
  if (!pa_acquire(err)) throw SourceError(err);
  const auto devices = enumerate();
  const InputDevice* chosen = nullptr;
  const std::string want = lower(options_.device);
  for (auto& d : devices)
    if ((want == "default" && d.is_default) || (want != "default" && lower(d.name).find(want) != std::string::npos)) {
      chosen = &d;
      break;
    }
  if (!chosen) {
    std::string names;
    for (auto& d : devices) names += (names.empty() ? "" : ", ") + ("'" + d.name + "'");
    pa_release();
    throw SourceError("no input device matching '" + options_.device + "' (input devices: " + (names.empty() ? "none" : names) + ")");
  }
  if (options_.channel < 0 || options_.channel >= chosen->channels) {
    const std::string n = chosen->name;
    const int ch = chosen->channels;
    pa_release();
    throw SourceError("device '" + n + "' has " + std::to_string(ch) + " input channel(s); channel " + std::to_string(options_.channel) + " asked for");
  }
  std::lock_guard reg(registry_mutex);
  if (auto existing = registry[chosen->index].lock(); existing && !existing->failed) {
    pa_release();  // the shared device holds its own reference
    device_ = existing;
  } else {
    auto d = std::make_shared<Device>();  // owns the pa_acquire reference taken above
    d->index = chosen->index;
    d->name = chosen->name;
    d->channels = std::min(chosen->channels, 8);
    d->queues.resize(static_cast<std::size_t>(d->channels));
    PaStreamParameters in{};
    in.device = chosen->index;
    in.channelCount = d->channels;
    in.sampleFormat = paFloat32;
    in.suggestedLatency = Pa_GetDeviceInfo(chosen->index)->defaultLowInputLatency;
    d->rate = Pa_IsFormatSupported(&in, nullptr, kSampleRate) == paFormatIsSupported ? kSampleRate : chosen->default_rate;
    PaError e = Pa_OpenStream(&d->stream, &in, nullptr, d->rate, paFramesPerBufferUnspecified, paNoFlag, &Device::callback, d.get());
    if (e == paNoError) e = Pa_SetStreamFinishedCallback(d->stream, &Device::finished);
    if (e == paNoError) e = Pa_StartStream(d->stream);
    if (e != paNoError) {
      const std::string why = Pa_GetErrorText(e);
      throw SourceError("cannot open '" + d->name + "': " + why);  // ~Device closes and releases
    }
    registry[chosen->index] = d;
    device_ = d;
  }
  next_sample_ = 0;
}

std::optional<AudioChunk> PortAudioSource::read() {
  if (!device_) throw SourceError("device not open");
  auto& d = *device_;
  const std::size_t want = static_cast<std::size_t>(std::max(1.0, to_seconds(options_.block) * d.rate));
  std::vector<float> raw;
  {
    std::unique_lock lock(d.mutex);
    auto& q = d.queues[static_cast<std::size_t>(options_.channel)];
    const bool got = d.ready.wait_for(lock, options_.timeout, [&] { return d.failed || q.size() >= want; });
    if (d.failed) throw SourceError("'" + d.name + "': " + d.error);
    if (!got) throw SourceError("no audio from '" + d.name + "' for " + std::to_string(to_seconds(options_.timeout)) + " s");
    raw.assign(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(want));
    q.erase(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(want));
  }
  if (!resampler_ || resampler_->from_rate() != static_cast<int>(d.rate)) resampler_ = std::make_unique<StreamResampler>(static_cast<int>(d.rate), kSampleRate);
  AudioChunk c;
  c.samples = resampler_->process(std::span<const float>(raw));
  if (next_sample_ == 0) start_ = clock_.now() - Duration(static_cast<std::int64_t>(to_seconds(options_.block) * 1e9));
  c.first_sample = next_sample_;
  c.time = start_ + Duration(next_sample_ * 1'000'000'000 / kSampleRate);
  next_sample_ += static_cast<std::int64_t>(c.samples.size());
  return c;
}

void PortAudioSource::close() { device_.reset(); }

}  // namespace dubravka::asr
