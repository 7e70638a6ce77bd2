#pragma once
// Where rendered frames go: an mp4 (or .avi/.mkv) through OpenCV's VideoWriter, or PNG files.
#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace dubravka::render {

class FrameWriter {
 public:
  // `path` ending in .mp4/.avi/.mkv: a video at `fps` (H.264 when available, else MPEG-4 part 2).
  // Ending in .png: one image; containing a printf pattern such as "%05d": one PNG per frame. Otherwise a
  // folder (created) of frame_00000.png, ... Throws std::runtime_error when the output cannot be opened.
  FrameWriter(const std::filesystem::path& path, double fps, cv::Size size);
  ~FrameWriter();
  void write(const cv::Mat& bgr);
  void close();
  int frames() const { return frames_; }
  bool is_video() const;
  std::string describe() const;  // "video out.mp4 (avc1)" or "PNG frames in dir/"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int frames_ = 0;
};

// Gives `video` (an mp4 from a FrameWriter) `wav` as its sound track with the ffmpeg program: the video
// stream is copied, the sound encoded as AAC and padded with silence or cut to the video's length. On
// failure (no ffmpeg, ffmpeg failed) the video stays as it was and `error` says why.
bool mux_audio(const std::filesystem::path& video, const std::filesystem::path& wav, std::string* error);

// `p` in single quotes for a POSIX shell (a quote inside becomes '\''): file names on ffmpeg command lines.
std::string shell_quoted(const std::filesystem::path& p);

}  // namespace dubravka::render
