#include "dubravka/asr/audio.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <samplerate.h>
#include <sndfile.h>

#include "dubravka/core/diagnostic.hpp"

namespace dubravka::asr {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, std::string reason) {
  throw InputError(Diagnostic{path, 0, 0, std::move(reason)});
}

std::int16_t to_i16(float v) {
  const float s = std::clamp(v, -1.0f, 1.0f) * 32767.0f;
  return static_cast<std::int16_t>(std::lround(s));
}

}  // namespace

PcmAudio load_wav(const std::filesystem::path& path, int channel, int target_rate) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a folder, not a WAV file");
  SF_INFO info{};
  SNDFILE* sf = sf_open(path.c_str(), SFM_READ, &info);
  if (!sf) fail(path, std::string("not a readable audio file: ") + sf_strerror(nullptr));
  struct Closer {
    SNDFILE* f;
    ~Closer() { sf_close(f); }
  } closer{sf};
  if (info.channels <= 0 || info.samplerate <= 0) fail(path, "no channels or no sample rate in the header");
  if (info.samplerate < 4000 || info.samplerate > 384000)
    fail(path, "sample rate " + std::to_string(info.samplerate) + " Hz is out of range (4000-384000)");
  if (channel >= info.channels)
    fail(path, "has " + std::to_string(info.channels) + " channel(s); channel " + std::to_string(channel) + " asked for");
  if (info.frames <= 0) fail(path, "holds no samples");
  if (info.frames > static_cast<sf_count_t>(info.samplerate) * 3600)
    fail(path, "longer than an hour; split it first");

  std::vector<float> interleaved(static_cast<std::size_t>(info.frames) * info.channels);
  const sf_count_t got = sf_readf_float(sf, interleaved.data(), info.frames);
  if (got <= 0) fail(path, std::string("cannot read samples: ") + sf_strerror(sf));
  if (got < info.frames) {
    // libsndfile shortens a cut-off data chunk; keep what is there but say so when nothing is.
    interleaved.resize(static_cast<std::size_t>(got) * info.channels);
  }
  std::vector<std::int16_t> mono(static_cast<std::size_t>(got));
  for (sf_count_t i = 0; i < got; ++i) {
    float v = 0;
    if (channel >= 0) {
      v = interleaved[static_cast<std::size_t>(i * info.channels + channel)];
    } else {
      for (int c = 0; c < info.channels; ++c) v += interleaved[static_cast<std::size_t>(i * info.channels + c)];
      v /= static_cast<float>(info.channels);
    }
    mono[static_cast<std::size_t>(i)] = to_i16(v);
  }
  PcmAudio out;
  out.sample_rate = target_rate;
  out.samples = info.samplerate == target_rate ? std::move(mono) : resample(mono, info.samplerate, target_rate);
  return out;
}

void save_wav(const std::filesystem::path& path, const PcmAudio& audio) {
  SF_INFO info{};
  info.samplerate = audio.sample_rate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* sf = sf_open(path.c_str(), SFM_WRITE, &info);
  if (!sf) fail(path, std::string("cannot create: ") + sf_strerror(nullptr));
  const sf_count_t n = static_cast<sf_count_t>(audio.samples.size());
  const sf_count_t written = sf_write_short(sf, audio.samples.data(), n);
  sf_close(sf);
  if (written != n) fail(path, "short write");
}

std::vector<std::int16_t> resample(std::span<const std::int16_t> in, int from_rate, int to_rate) {
  if (from_rate <= 0 || to_rate <= 0) throw std::invalid_argument("resample: sample rates must be positive");
  if (in.empty()) return {};
  if (from_rate == to_rate) return {in.begin(), in.end()};
  std::vector<float> fin(in.size());
  src_short_to_float_array(in.data(), fin.data(), static_cast<int>(in.size()));
  const double ratio = static_cast<double>(to_rate) / from_rate;
  std::vector<float> fout(static_cast<std::size_t>(std::ceil(in.size() * ratio)) + 16);
  SRC_DATA d{};
  d.data_in = fin.data();
  d.input_frames = static_cast<long>(fin.size());
  d.data_out = fout.data();
  d.output_frames = static_cast<long>(fout.size());
  d.src_ratio = ratio;
  const int err = src_simple(&d, SRC_SINC_BEST_QUALITY, 1);
  if (err != 0) throw std::runtime_error(std::string("libsamplerate: ") + src_strerror(err));
  std::vector<std::int16_t> out(static_cast<std::size_t>(d.output_frames_gen));
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = to_i16(fout[i]);
  return out;
}

struct StreamResampler::State {
  SRC_STATE* src = nullptr;
  ~State() {
    if (src) src_delete(src);
  }
};

StreamResampler::StreamResampler(int from_rate, int to_rate) : state_(std::make_unique<State>()), from_(from_rate), to_(to_rate) {
  if (from_rate <= 0 || to_rate <= 0) throw std::invalid_argument("StreamResampler: sample rates must be positive");
  int err = 0;
  state_->src = src_new(SRC_SINC_MEDIUM_QUALITY, 1, &err);
  if (!state_->src) throw std::runtime_error(std::string("libsamplerate: ") + src_strerror(err));
}

StreamResampler::~StreamResampler() = default;

std::vector<std::int16_t> StreamResampler::process(std::span<const float> in) {
  if (from_ == to_) {
    std::vector<std::int16_t> out(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) out[i] = to_i16(in[i]);
    return out;
  }
  const double ratio = static_cast<double>(to_) / from_;
  std::vector<float> fout(static_cast<std::size_t>(std::ceil(in.size() * ratio)) + 64);
  std::vector<std::int16_t> out;
  SRC_DATA d{};
  d.data_in = in.data();
  d.input_frames = static_cast<long>(in.size());
  d.src_ratio = ratio;
  d.end_of_input = 0;
  while (true) {
    d.data_out = fout.data();
    d.output_frames = static_cast<long>(fout.size());
    const int err = src_process(state_->src, &d);
    if (err != 0) throw std::runtime_error(std::string("libsamplerate: ") + src_strerror(err));
    for (long i = 0; i < d.output_frames_gen; ++i) out.push_back(to_i16(fout[static_cast<std::size_t>(i)]));
    d.data_in += d.input_frames_used;
    d.input_frames -= d.input_frames_used;
    if (d.input_frames <= 0 && d.output_frames_gen == 0) break;
    if (d.input_frames <= 0 && d.output_frames_gen < d.output_frames) break;
  }
  return out;
}

std::vector<std::int16_t> StreamResampler::process(std::span<const std::int16_t> in) {
  std::vector<float> f(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) f[i] = static_cast<float>(in[i]) / 32768.0f;
  return process(std::span<const float>(f));
}

double level_db(std::span<const std::int16_t> samples) {
  if (samples.empty()) return -120.0;
  double sum = 0;
  for (auto s : samples) {
    const double v = s / 32768.0;
    sum += v * v;
  }
  const double ms = sum / static_cast<double>(samples.size());
  return ms <= 1e-12 ? -120.0 : 10.0 * std::log10(ms);
}

}  // namespace dubravka::asr
