// Checks a session's media files against its description, with OpenCV (video) and libsndfile (audio).
#include <cmath>
#include <fstream>

#include <opencv2/videoio.hpp>
#include <sndfile.h>

#include "dubravka/core/session.hpp"
#include "dubravka/core/sound_file.hpp"

namespace dubravka {
namespace {

std::string describe_missing(const std::filesystem::path& p) {
  std::error_code ec;
  if (!std::filesystem::exists(p, ec)) return "not found";
  if (std::filesystem::is_directory(p, ec)) return "is a folder, not a file";
  return "cannot be read";
}

void load_timestamps(CameraSpec& cam, std::vector<Diagnostic>& errors) {
  std::ifstream in(cam.timestamps_file);
  if (!in) {
    errors.push_back({cam.timestamps_file, 0, 0, "timestamps file " + describe_missing(cam.timestamps_file)});
    return;
  }
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    char* end = nullptr;
    const double s = std::strtod(line.c_str(), &end);
    if (end == line.c_str() || !std::isfinite(s) || s < 0) {
      errors.push_back({cam.timestamps_file, n, 1, "'" + line + "' is not a time in seconds >= 0"});
      return;
    }
    const Duration t = from_seconds(s);
    if (!cam.timestamps.empty() && t < cam.timestamps.back()) {
      errors.push_back({cam.timestamps_file, n, 1, "times must not decrease"});
      return;
    }
    cam.timestamps.push_back(t);
  }
}

void verify_camera(CameraSpec& cam, const SessionLoadOptions& options, std::vector<Diagnostic>& errors,
                   std::vector<Diagnostic>& warnings) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(cam.file, ec)) {
    errors.push_back({cam.file, 0, 0, "camera '" + cam.id + "' video " + describe_missing(cam.file)});
    return;
  }
  cv::VideoCapture video(cam.file.string(), cv::CAP_FFMPEG);
  if (!video.isOpened()) {
    errors.push_back({cam.file, 0, 0, "camera '" + cam.id + "': not a video OpenCV can open (corrupt, truncated or an unknown format)"});
    return;
  }
  const int width = static_cast<int>(video.get(cv::CAP_PROP_FRAME_WIDTH));
  const int height = static_cast<int>(video.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (width != cam.width || height != cam.height) {
    errors.push_back({cam.file, 0, 0, "camera '" + cam.id + "': video is " + std::to_string(width) + "x" + std::to_string(height) +
                                          ", session.json says " + std::to_string(cam.width) + "x" + std::to_string(cam.height)});
    return;
  }
  const double fps = video.get(cv::CAP_PROP_FPS);
  if (fps > 0 && std::abs(fps - cam.fps) > 0.01 * cam.fps && cam.timestamps_file.empty())
    errors.push_back({cam.file, 0, 0, "camera '" + cam.id + "': video runs at " + std::to_string(fps) +
                                          " frames/s, session.json says " + std::to_string(cam.fps)});
  const auto declared = static_cast<std::int64_t>(video.get(cv::CAP_PROP_FRAME_COUNT));
  std::int64_t frames = 0;
  // A stream without an index (the raw MJPEG that `dubravka record` writes) declares no count: only
  // decoding tells, even when asked to be quick.
  if (options.decode_all_frames || declared <= 0) {
    cv::Mat frame;
    while (video.read(frame)) {
      if (frame.empty() || frame.cols != cam.width || frame.rows != cam.height) break;
      ++frames;
    }
    if (frames == 0) {
      errors.push_back({cam.file, 0, 0, "camera '" + cam.id + "': no frame could be decoded"});
      return;
    }
    if (declared > 0 && frames < declared) {
      errors.push_back({cam.file, 0, 0, "camera '" + cam.id + "': truncated or corrupt: decoded " + std::to_string(frames) +
                                            " of the " + std::to_string(declared) + " frames the file declares"});
      return;
    }
  } else {
    frames = declared;
  }
  cam.frame_count = frames;
  if (!cam.timestamps_file.empty()) {
    load_timestamps(cam, errors);
    if (!cam.timestamps.empty() && static_cast<std::int64_t>(cam.timestamps.size()) != frames)
      errors.push_back({cam.timestamps_file, 0, 0, "has " + std::to_string(cam.timestamps.size()) + " times for " +
                                                       std::to_string(frames) + " frames"});
  }
  (void)warnings;
}

void verify_microphone(MicrophoneSpec& mic, std::vector<Diagnostic>& errors) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(mic.file, ec)) {
    errors.push_back({mic.file, 0, 0, "microphone '" + mic.id + "' recording " + describe_missing(mic.file)});
    return;
  }
  SF_INFO info{};
  SNDFILE* sf = sf_open(mic.file.c_str(), SFM_READ, &info);
  if (!sf) {
    errors.push_back({mic.file, 0, 0, std::string("microphone '") + mic.id + "': not a readable sound file: " + sf_strerror(nullptr)});
    return;
  }
  const bool cut_off = sound_file_cut_off(sf);
  sf_close(sf);
  if (info.samplerate != kSessionSampleRate)
    errors.push_back({mic.file, 0, 0, "microphone '" + mic.id + "': sample rate is " + std::to_string(info.samplerate) +
                                         " Hz; recordings must be " + std::to_string(kSessionSampleRate) + " Hz"});
  if (info.channels != 1)
    errors.push_back({mic.file, 0, 0, "microphone '" + mic.id + "': has " + std::to_string(info.channels) +
                                         " channels; each microphone file must be mono"});
  if (info.frames <= 0) errors.push_back({mic.file, 0, 0, "microphone '" + mic.id + "': holds no samples"});
  if (cut_off)
    errors.push_back({mic.file, 0, 0, "microphone '" + mic.id + "': truncated (the header promises more data than the file holds)"});
  mic.sample_count = info.frames;
}

}  // namespace

bool sound_file_cut_off(SNDFILE* sf) {
  char log[4096] = {};
  sf_command(sf, SFC_GET_LOG_INFO, log, sizeof log);
  const std::string text(log);
  return text.find("should be") != std::string::npos || text.find("truncated") != std::string::npos ||
         text.find("larger than") != std::string::npos;
}

void verify_session_media(Session& session, const SessionLoadOptions& options) {
  std::vector<Diagnostic> errors;
  for (auto& cam : session.cameras) verify_camera(cam, options, errors, session.warnings);
  for (auto& mic : session.microphones) verify_microphone(mic, errors);
  if (!errors.empty()) throw InputError(errors);

  Duration longest{};
  for (const auto& cam : session.cameras)
    longest = std::max(longest, cam.frame_time(cam.frame_count));
  for (const auto& mic : session.microphones)
    longest = std::max(longest, mic.start_offset + from_seconds(static_cast<double>(mic.sample_count) / mic.sample_rate));
  if (session.duration == Duration::zero()) {
    session.duration = longest;
  } else if (longest + std::chrono::seconds(1) < session.duration) {
    session.warnings.push_back({session.file, 0, 0, "duration_s is " + std::to_string(to_seconds(session.duration)) +
                                                        " s but the media last only " + std::to_string(to_seconds(longest)) + " s"});
  }
}

}  // namespace dubravka
