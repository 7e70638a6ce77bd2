#pragma once
// Where rendered frames go: a video (H.264 through the ffmpeg program when it exists, else OpenCV's
// VideoWriter) or PNG files.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace dubravka::render {

struct FrameWriterOptions {
  // x264's speed preset for the ffmpeg path: "medium" is x264's default, what OpenCV's writer uses;
  // "veryfast" takes about a quarter of its CPU time at 640x360 (what a machine drawing with llvmpipe needs).
  std::string preset = "medium";
  int crf = 23;
};

class FrameWriter {
 public:
  // `path` ending in .mp4/.mkv/.mov: an H.264 video at `fps`, raw frames piped into ffmpeg with x264 in its
  // CPU-independent mode, so the same frames always give the same file (frame_writer.cpp says why); without
  // ffmpeg, and for .avi, OpenCV's VideoWriter (H.264 when available, else MPEG-4 part 2, else MJPEG), which
  // does not promise that. Ending in .png: one image; containing a printf pattern such as "%05d": one PNG per
  // frame. Otherwise a folder (created) of frame_00000.png, ... Throws std::runtime_error naming the file
  // when the output cannot be opened or written.
  FrameWriter(const std::filesystem::path& path, double fps, cv::Size size, FrameWriterOptions options = {});
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;
  void write(const cv::Mat& bgr);
  void close();  // throws when ffmpeg failed to write the video
  int frames() const { return frames_; }
  bool is_video() const;
  std::string describe() const;  // "video out.mp4 (H.264, ffmpeg)" or "PNG frames in dir/"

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

// Whether the ffmpeg program can be run (looked up once).
bool have_ffmpeg();

}  // namespace dubravka::render
