#include "dubravka/core/session_reader.hpp"

#include <opencv2/videoio.hpp>
#include <sndfile.h>

namespace dubravka {

// One camera or microphone of the session, read ahead by one item.
struct SessionReader::Stream {
  virtual ~Stream() = default;
  virtual std::optional<SessionEvent> read() = 0;  // nullopt at the end (or on failure)
  std::optional<SessionEvent> head;
  bool ended = false;
  int order = 0;  // tie-breaker at equal times: declaration order, cameras first
  std::string device;
};

namespace {

class CameraStream final : public SessionReader::Stream {
 public:
  CameraStream(const Session& session, const CameraSpec& cam, std::vector<Diagnostic>& problems)
      : session_(session), cam_(cam), problems_(problems), video_(cam.file.string(), cv::CAP_FFMPEG) {
    device = "camera." + cam.id;
    if (!video_.isOpened()) problems_.push_back({cam.file, 0, 0, "camera '" + cam.id + "': cannot open the video"});
  }
  std::optional<SessionEvent> read() override {
    if (!video_.isOpened()) return std::nullopt;
    if (cam_.frame_count > 0 && index_ >= cam_.frame_count) return std::nullopt;
    cv::Mat image;
    if (!video_.read(image) || image.empty()) {
      if (cam_.frame_count > 0 && index_ < cam_.frame_count)
        problems_.push_back({cam_.file, 0, 0, "camera '" + cam_.id + "': frame " + std::to_string(index_) +
                                                  " could not be decoded; the stream ends there"});
      return std::nullopt;
    }
    SessionEvent e{session_.start + cam_.frame_time(index_), device, VideoFrame{cam_.id, index_, std::move(image)}};
    ++index_;
    return e;
  }

 private:
  const Session& session_;
  const CameraSpec& cam_;
  std::vector<Diagnostic>& problems_;
  cv::VideoCapture video_;
  std::int64_t index_ = 0;
};

class MicrophoneStream final : public SessionReader::Stream {
 public:
  MicrophoneStream(const Session& session, const MicrophoneSpec& mic, Duration block, std::vector<Diagnostic>& problems)
      : session_(session), mic_(mic), problems_(problems) {
    device = "mic." + mic.id;
    SF_INFO info{};
    sf_ = sf_open(mic.file.c_str(), SFM_READ, &info);
    if (!sf_) problems_.push_back({mic.file, 0, 0, "microphone '" + mic.id + "': cannot open: " + sf_strerror(nullptr)});
    rate_ = info.samplerate > 0 ? info.samplerate : mic.sample_rate;
    block_samples_ = std::max<std::int64_t>(1, block.count() * rate_ / 1'000'000'000);
  }
  ~MicrophoneStream() override {
    if (sf_) sf_close(sf_);
  }
  std::optional<SessionEvent> read() override {
    if (!sf_) return std::nullopt;
    AudioBlock block;
    block.microphone = mic_.id;
    block.area = mic_.area;
    block.sample_rate = rate_;
    block.first_sample = position_;
    block.samples.resize(static_cast<std::size_t>(block_samples_));
    const sf_count_t got = sf_read_short(sf_, block.samples.data(), block_samples_);
    if (got <= 0) {
      if (sf_error(sf_) != SF_ERR_NO_ERROR)
        problems_.push_back({mic_.file, 0, 0, "microphone '" + mic_.id + "': read failed at sample " +
                                                  std::to_string(position_) + ": " + sf_strerror(sf_)});
      return std::nullopt;
    }
    block.samples.resize(static_cast<std::size_t>(got));
    const Duration at = mic_.start_offset + Duration(position_ * 1'000'000'000 / rate_);
    position_ += got;
    return SessionEvent{session_.start + at, device, std::move(block)};
  }

 private:
  const Session& session_;
  const MicrophoneSpec& mic_;
  std::vector<Diagnostic>& problems_;
  SNDFILE* sf_ = nullptr;
  int rate_ = kSessionSampleRate;
  std::int64_t block_samples_ = 320;
  std::int64_t position_ = 0;
};

}  // namespace

SessionReader::SessionReader(const Session& session, VirtualClock& clock, SessionReaderOptions options)
    : session_(session), clock_(clock) {
  int order = 0;
  for (const auto& cam : session_.cameras) {
    streams_.push_back(std::make_unique<CameraStream>(session_, cam, problems_));
    streams_.back()->order = order++;
  }
  for (const auto& mic : session_.microphones) {
    streams_.push_back(std::make_unique<MicrophoneStream>(session_, mic, options.audio_block, problems_));
    streams_.back()->order = order++;
  }
  for (auto& s : streams_) {
    const std::size_t before = problems_.size();
    s->head = s->read();
    if (!s->head) {
      s->ended = true;
      status_changes_.push_back({s->device, SourceStatus::State::Failed,
                                 problems_.size() > before ? problems_.back().reason : "no data"});
    } else {
      status_changes_.push_back({s->device, SourceStatus::State::Started, ""});
    }
  }
  clock_.set(session_.start);
}

SessionReader::~SessionReader() = default;

SessionReader::Stream* SessionReader::earliest() const {
  Stream* best = nullptr;
  for (const auto& s : streams_) {
    if (!s->head) continue;
    if (!best || s->head->time < best->head->time) best = s.get();  // equal times keep the earlier stream
  }
  return best;
}

std::optional<TimePoint> SessionReader::next_time() const {
  const Stream* best = earliest();
  return best ? std::optional<TimePoint>(best->head->time) : std::nullopt;
}

std::optional<SessionEvent> SessionReader::next() {
  Stream* best = earliest();
  if (!best) return std::nullopt;
  SessionEvent event = std::move(*best->head);
  const std::size_t before = problems_.size();
  best->head = best->read();
  if (!best->head && !best->ended) {
    best->ended = true;
    if (problems_.size() > before)
      status_changes_.push_back({best->device, SourceStatus::State::Failed, problems_.back().reason});
    else
      status_changes_.push_back({best->device, SourceStatus::State::Ended, ""});
  }
  clock_.set(event.time);
  return event;
}

std::vector<SourceStatus> SessionReader::take_status_changes() {
  std::vector<SourceStatus> out;
  out.swap(status_changes_);
  return out;
}

ReplayStats replay_session(const Session& session, Bus& bus, VirtualClock& clock, const ReplayOptions& options) {
  ReplayStats stats;
  SessionReader reader(session, clock, options.reader);
  const bool paced = options.speed > 0 && options.wall != nullptr;
  const TimePoint wall_start = paced ? options.wall->now() : TimePoint{};

  auto announce = [&](TimePoint at) {
    for (auto& status : reader.take_status_changes()) {
      const bool finished = status.state == SourceStatus::State::Ended || status.state == SourceStatus::State::Failed;
      const std::string device = status.device;
      bus.publish(make_message(std::move(status), device, at, clock));
      if (finished) bus.end_of_stream(device);
    }
  };
  announce(session.start);
  while (auto due = reader.next_time()) {
    if (paced) {
      const auto since_start = *due - session.start;
      const auto wall_due = wall_start + Duration(static_cast<std::int64_t>(since_start.count() / options.speed));
      if (!options.wall->sleep_until(wall_due)) break;  // interrupted: stop the replay
    }
    auto event = reader.next();
    const TimePoint at = event->time;
    stats.played = at - session.start;
    if (auto* frame = std::get_if<VideoFrame>(&event->data)) {
      ++stats.frames;
      bus.publish(make_message(std::move(*frame), event->source, at, clock));
    } else if (auto* block = std::get_if<AudioBlock>(&event->data)) {
      ++stats.audio_blocks;
      stats.audio_samples += static_cast<std::int64_t>(block->samples.size());
      bus.publish(make_message(std::move(*block), event->source, at, clock));
    }
    announce(at);
  }
  announce(clock.now());
  stats.problems = reader.problems();
  return stats;
}

}  // namespace dubravka
