// The session recorder: JPEG frames and timestamp lines appended with plain POSIX writes (so a failed
// write is seen and undone), audio through libsndfile with its header updated on every write.
#include "dubravka/kiosk/recorder.hpp"

#include <fcntl.h>
#include <sndfile.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <optional>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include "dubravka/core/media.hpp"
#include "dubravka/core/message_types.hpp"

namespace dubravka::kiosk {
namespace {

constexpr mode_t kFileMode = 0600;
constexpr mode_t kDirMode = 0700;

int create_file(const std::filesystem::path& p) {
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, kFileMode);
  if (fd < 0) throw std::runtime_error("cannot create " + p.string() + ": " + std::strerror(errno));
  return fd;
}

// Writes all of `data` or says why not.
bool write_all(int fd, const void* data, std::size_t size, std::string& error) {
  const auto* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = n < 0 ? std::strerror(errno) : "nothing written";
      return false;
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

struct SessionRecorder::Impl {
  struct Camera {
    CameraSpec spec;
    int video = -1, stamps = -1;
    off_t video_size = 0, stamps_size = 0;
    std::optional<TimePoint> first;
    double last_t = 0;  // the last frame's time from the first
    std::int64_t frames = 0;
  };
  struct Mic {
    MicrophoneSpec spec;
    SNDFILE* wav = nullptr;
    std::optional<TimePoint> first;
    std::int64_t first_sample = 0;  // the source's index of our sample 0
    std::int64_t samples = 0;
  };

  Impl(Clock& clock, std::filesystem::path dir, RecorderOptions options) : clock(clock), dir(std::move(dir)), options(std::move(options)) {}

  void on_frame(const VideoFrame& f, TimePoint origin) {
    std::lock_guard lock(mutex);
    if (stopped || finished) return;
    Camera* cam = nullptr;
    for (auto& c : cameras)
      if (c.spec.id == f.camera) cam = &c;
    if (!cam || f.image.empty()) return;
    if (f.image.cols != cam->spec.width || f.image.rows != cam->spec.height) {
      stop("camera " + cam->spec.id + " changed size to " + std::to_string(f.image.cols) + "x" + std::to_string(f.image.rows));
      return;
    }
    if (!limit(origin)) return;
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", f.image, jpeg, {cv::IMWRITE_JPEG_QUALITY, options.jpeg_quality});
    if (!cam->first) cam->first = origin;
    const double t = std::max(0.0, to_seconds(origin - *cam->first));
    char line[64];
    const int len = std::snprintf(line, sizeof line, "%.6f\n", t);
    std::string error;
    if (!write_all(cam->video, jpeg.data(), jpeg.size(), error) || !write_all(cam->stamps, line, static_cast<std::size_t>(len), error)) {
      // Cut off the half-written frame and its line: the files stay a valid session.
      (void)!::ftruncate(cam->video, cam->video_size);
      (void)!::ftruncate(cam->stamps, cam->stamps_size);
      if (cam->frames == 0) cam->first.reset();
      stop("writing camera " + cam->spec.id + " failed: " + error);
      return;
    }
    cam->video_size += static_cast<off_t>(jpeg.size());
    cam->stamps_size += len;
    cam->last_t = t;
    ++cam->frames;
    write_description_once();
  }

  void on_audio(const AudioBlock& b, TimePoint origin) {
    std::lock_guard lock(mutex);
    if (stopped || finished) return;
    Mic* mic = nullptr;
    for (auto& m : mics)
      if (m.spec.id == b.microphone) mic = &m;
    if (!mic || b.samples.empty()) return;
    if (!limit(origin)) return;
    if (!mic->first) {
      mic->first = origin;
      mic->first_sample = b.first_sample;
    }
    // A gap in the stream (a device that dropped out) is silence, so later audio keeps its time.
    std::int64_t at = b.first_sample - mic->first_sample;
    std::vector<std::int16_t> block;
    if (at > mic->samples) block.assign(static_cast<std::size_t>(std::min<std::int64_t>(at - mic->samples, 60LL * kSessionSampleRate)), 0);
    const std::size_t skip = at < mic->samples ? static_cast<std::size_t>(std::min<std::int64_t>(mic->samples - at, static_cast<std::int64_t>(b.samples.size()))) : 0;
    block.insert(block.end(), b.samples.begin() + static_cast<std::ptrdiff_t>(skip), b.samples.end());
    if (block.empty()) return;
    const sf_count_t written = sf_write_short(mic->wav, block.data(), static_cast<sf_count_t>(block.size()));
    mic->samples += written;
    if (written != static_cast<sf_count_t>(block.size())) {
      stop("writing microphone " + mic->spec.id + " failed: " + sf_strerror(mic->wav));
      return;
    }
    write_description_once();
  }

  // The length limit: false (and stopped) once reached.
  bool limit(TimePoint origin) {
    if (options.max_duration > Duration{} && start() && origin - *start() >= options.max_duration) {
      stop("reached the length limit of " + std::to_string(to_seconds(options.max_duration)) + " s");
      return false;
    }
    return true;
  }

  void stop(const std::string& why) {
    if (stopped) return;
    stopped = true;
    reason = why;
    spdlog::error("record: {}; stopped, the session so far is kept in {}", why, dir.string());
  }

  std::optional<TimePoint> start() const {
    std::optional<TimePoint> s;
    for (const auto& c : cameras)
      if (c.first && (!s || *c.first < *s)) s = c.first;
    for (const auto& m : mics)
      if (m.first && (!s || *m.first < *s)) s = m.first;
    return s;
  }

  // session.json as soon as every stream has its first item, so the folder is a session from then on
  // even if the process dies; rewritten with the measured duration at the end.
  void write_description_once() {
    if (described) return;
    for (const auto& c : cameras)
      if (!c.first) return;
    for (const auto& m : mics)
      if (!m.first) return;
    described = write_description(false);
  }

  bool write_description(bool with_duration) {
    const auto s0 = start();
    if (!s0) return false;
    Session s;
    s.dir = dir;
    s.name = options.name.empty() ? dir.filename().string() : options.name;
    s.description = options.description;
    s.start = *s0;
    TimePoint end = *s0;
    for (auto& c : cameras) {
      if (!c.first) continue;
      CameraSpec spec = c.spec;
      spec.start_offset = *c.first - *s0;
      // The rate it delivered at (the timestamps file has every frame's time; this is for readers).
      if (c.frames > 1 && c.last_t > 0) spec.fps = std::round(1000.0 * static_cast<double>(c.frames - 1) / c.last_t) / 1000;
      s.cameras.push_back(spec);
    }
    for (auto& m : mics) {
      if (!m.first) continue;
      MicrophoneSpec spec = m.spec;
      spec.start_offset = *m.first - *s0;
      s.microphones.push_back(spec);
      end = std::max(end, *m.first + Duration(m.samples * 1'000'000'000 / kSessionSampleRate));
    }
    for (auto& c : cameras)
      if (c.first) end = std::max(end, *c.first + from_seconds(c.last_t + 1 / std::max(1.0, c.spec.fps)));
    auto j = session_to_json(s);
    if (with_duration && end > *s0) j["duration_s"] = to_seconds(end - *s0);
    else j.erase("duration_s");
    const std::string text = j.dump(2) + "\n";
    const auto tmp = dir / "session.json.tmp";
    std::filesystem::remove(tmp);
    std::string error;
    try {
      const int fd = create_file(tmp);
      const bool ok = write_all(fd, text.data(), text.size(), error) && ::fsync(fd) == 0;
      ::close(fd);
      if (!ok) throw std::runtime_error(error);
      std::filesystem::rename(tmp, dir / "session.json");
    } catch (const std::exception& e) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      spdlog::error("record: cannot write {}: {}", (dir / "session.json").string(), e.what());
      return false;
    }
    seconds = to_seconds(end - *s0);
    return true;
  }

  Clock& clock;
  std::filesystem::path dir;
  RecorderOptions options;
  std::mutex mutex;
  std::vector<Camera> cameras;
  std::vector<Mic> mics;
  bool stopped = false, finished = false, described = false;
  std::string reason;
  double seconds = 0;
  std::vector<Subscription> subscriptions;
};

SessionRecorder::SessionRecorder(Bus& bus, Clock& clock, std::filesystem::path dir, std::vector<CameraSpec> cameras,
                                 std::vector<MicrophoneSpec> microphones, RecorderOptions options)
    : impl_(std::make_unique<Impl>(clock, dir, std::move(options))) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec)) {
    if (!std::filesystem::is_directory(dir, ec)) throw std::runtime_error(dir.string() + " exists and is not a folder: refusing to overwrite it");
    if (!std::filesystem::is_empty(dir, ec)) throw std::runtime_error(dir.string() + " exists and is not empty: refusing to overwrite a recording");
    ::chmod(dir.c_str(), kDirMode);
  } else {
    if (!dir.parent_path().empty()) std::filesystem::create_directories(dir.parent_path(), ec);
    if (::mkdir(dir.c_str(), kDirMode) != 0) throw std::runtime_error("cannot create " + dir.string() + ": " + std::strerror(errno));
  }
  for (auto& c : cameras) {
    Impl::Camera cam;
    cam.spec = c;
    cam.spec.file = dir / (c.id + ".mjpeg");
    cam.spec.timestamps_file = dir / (c.id + ".ts");
    cam.video = create_file(cam.spec.file);
    cam.stamps = create_file(cam.spec.timestamps_file);
    impl_->cameras.push_back(std::move(cam));
  }
  for (auto& m : microphones) {
    Impl::Mic mic;
    mic.spec = m;
    mic.spec.file = dir / ("mic_" + m.id + ".wav");
    mic.spec.sample_rate = kSessionSampleRate;
    SF_INFO info{};
    info.samplerate = kSessionSampleRate;
    info.channels = 1;
    info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
    mic.wav = sf_open_fd(create_file(mic.spec.file), SFM_WRITE, &info, SF_TRUE);
    if (!mic.wav) throw std::runtime_error("cannot write " + mic.spec.file.string() + ": " + sf_strerror(nullptr));
    // The header follows every write: a recording cut short (full disk, power) is still a valid WAV.
    sf_command(mic.wav, SFC_SET_UPDATE_HEADER_AUTO, nullptr, SF_TRUE);
    impl_->mics.push_back(std::move(mic));
  }
  SubscribeOptions o;
  o.name = "recorder";
  o.delivery = Delivery::Inline;
  Impl* impl = impl_.get();
  impl_->subscriptions.push_back(bus.subscribe(std::string(types::kCameraFrame), [impl](const Message& m) {
    if (const auto* f = m.get<VideoFrame>()) impl->on_frame(*f, m.origin);
  }, o));
  impl_->subscriptions.push_back(bus.subscribe(std::string(types::kAudioBlock), [impl](const Message& m) {
    if (const auto* b = m.get<AudioBlock>()) impl->on_audio(*b, m.origin);
  }, o));
}

SessionRecorder::~SessionRecorder() {
  if (!impl_->finished) finish();
}

bool SessionRecorder::stopped() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->stopped;
}

RecordingResult SessionRecorder::finish() {
  for (auto& s : impl_->subscriptions) s.unsubscribe();
  std::lock_guard lock(impl_->mutex);
  Impl& d = *impl_;
  RecordingResult r;
  r.dir = d.dir;
  if (d.finished) return r;
  d.finished = true;
  for (auto& c : d.cameras) {
    ::close(c.video);
    ::close(c.stamps);
    r.frames.push_back(c.frames);
  }
  for (auto& m : d.mics) {
    sf_close(m.wav);
    r.samples.push_back(m.samples);
  }
  // Streams that delivered nothing are not part of the session: their empty files go.
  std::error_code ec;
  for (auto& c : d.cameras)
    if (!c.first) {
      std::filesystem::remove(c.spec.file, ec);
      std::filesystem::remove(c.spec.timestamps_file, ec);
    }
  for (auto& m : d.mics)
    if (!m.first) std::filesystem::remove(m.spec.file, ec);
  if (!d.write_description(true) && !d.described && !d.stopped) {
    d.stopped = true;
    d.reason = d.start() ? "session.json could not be written" : "nothing was recorded";
  }
  r.seconds = d.seconds;
  r.stopped_early = d.stopped;
  r.reason = d.reason;
  return r;
}

}  // namespace dubravka::kiosk
