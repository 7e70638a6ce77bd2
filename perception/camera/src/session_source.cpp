// One camera of a recorded session through the foundation's SessionReader.
#include "dubravka/core/session_reader.hpp"
#include "dubravka/perception/camera.hpp"

namespace dubravka::perception {
namespace {

class SessionSource final : public FrameSource {
 public:
  SessionSource(const Session& session, std::string camera_id, VirtualClock& clock)
      : session_(session), id_(std::move(camera_id)), clock_(clock) {
    // Only this camera: the reader would otherwise decode the other cameras and the microphones too.
    session_.microphones.clear();
    std::erase_if(session_.cameras, [&](const CameraSpec& c) { return c.id != id_; });
  }

  const std::string& id() const override { return id_; }
  std::string describe() const override { return "session " + session_.name + " camera " + id_; }
  bool live() const override { return false; }

  bool open(std::string& error) override {
    if (session_.cameras.empty()) {
      error = "session " + session_.name + " has no camera '" + id_ + "'";
      return false;
    }
    reader_ = std::make_unique<SessionReader>(session_, clock_);
    for (const auto& s : reader_->take_status_changes()) {
      if (s.state == SourceStatus::State::Failed) {
        error = s.detail;
        reader_.reset();
        return false;
      }
    }
    return true;
  }

  ReadResult read(CapturedFrame& frame) override {
    if (!reader_) return {ReadStatus::Failed, "not open"};
    auto event = reader_->next();
    if (!event) {
      if (!pending_failure_.empty()) return {ReadStatus::Failed, pending_failure_};
      for (const auto& s : reader_->take_status_changes())
        if (s.state == SourceStatus::State::Failed) return {ReadStatus::Failed, s.detail};
      return {ReadStatus::End, "end of the recording"};
    }
    auto& video = std::get<VideoFrame>(event->data);
    frame.image = std::move(video.image);
    frame.index = video.index;
    frame.time = event->time;
    // A stream that broke after this frame is reported on the next read.
    for (const auto& s : reader_->take_status_changes())
      if (s.state == SourceStatus::State::Failed) pending_failure_ = s.detail;
    return {ReadStatus::Frame, ""};
  }

  void close() override { reader_.reset(); }

 private:
  Session session_;
  std::string id_;
  VirtualClock& clock_;
  std::unique_ptr<SessionReader> reader_;
  std::string pending_failure_;
};

}  // namespace

std::unique_ptr<FrameSource> make_session_source(const Session& session, std::string camera_id, VirtualClock& clock) {
  return std::make_unique<SessionSource>(session, std::move(camera_id), clock);
}

}  // namespace dubravka::perception
