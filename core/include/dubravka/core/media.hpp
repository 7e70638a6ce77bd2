#pragma once
// Raw input on the bus: camera frames and microphone blocks, and the state of their sources.
// In the event log these carry their metadata only; the pixels and samples stay in the recording.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>

namespace dubravka {

struct VideoFrame {
  static constexpr std::string_view kType = "input.camera.frame";
  std::string camera;        // camera id
  std::int64_t index = 0;    // frame number in its stream, from 0
  cv::Mat image;             // BGR, 8 bit; shared, not copied, between subscribers: do not modify
};
void to_json(nlohmann::json& j, const VideoFrame& f);
void from_json(const nlohmann::json& j, VideoFrame& f);

struct AudioBlock {
  static constexpr std::string_view kType = "input.audio.block";
  std::string microphone;          // microphone id
  std::string area;                // user area the microphone serves ("left", "right")
  int sample_rate = 16000;
  std::int64_t first_sample = 0;   // index of samples[0] in the stream
  std::vector<std::int16_t> samples;
};
void to_json(nlohmann::json& j, const AudioBlock& b);
void from_json(const nlohmann::json& j, AudioBlock& b);

// Frames on request (docs/mqtt.md): camera frames never cross the broker; a monitor or a remote
// operator asks for one and the process beside the camera answers with its newest frame as a JPEG.
struct CameraSnapshotRequest {
  static constexpr std::string_view kType = "input.camera.snapshot.request";
  std::string camera;     // camera id ("" : the first camera that has a frame)
  std::string id;         // echoed in the answer, so a client knows its own
  int quality = 80;       // JPEG quality 1..100
  int max_width = 0;      // scaled down to at most this width (0: as the camera delivers it)
};
void to_json(nlohmann::json& j, const CameraSnapshotRequest& r);
void from_json(const nlohmann::json& j, CameraSnapshotRequest& r);

struct CameraSnapshot {
  static constexpr std::string_view kType = "input.camera.snapshot";
  std::string camera;
  std::string id;            // the request's
  std::int64_t index = -1;   // the frame's number in its stream (-1: no frame, see error)
  int width = 0;             // of the JPEG
  int height = 0;
  std::vector<std::uint8_t> jpeg;  // base64 in JSON
  std::string error;         // why there is no picture ("" when there is)
  std::vector<std::string> cameras;  // the cameras that have delivered frames (none yet: ask again later)
};
void to_json(nlohmann::json& j, const CameraSnapshot& s);
void from_json(const nlohmann::json& j, CameraSnapshot& s);

// A camera or microphone started, ended, failed or came back; the rest of the system goes on.
struct SourceStatus {
  static constexpr std::string_view kType = "input.source.status";
  enum class State { Started, Ended, Failed, Recovered };
  std::string device;
  State state = State::Started;
  std::string detail;
};
void to_json(nlohmann::json& j, const SourceStatus& s);
void from_json(const nlohmann::json& j, SourceStatus& s);

}  // namespace dubravka
