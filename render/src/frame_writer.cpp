#include "dubravka/render/frame_writer.hpp"

#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <stdexcept>

#include <pthread.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

namespace dubravka::render {

namespace {

// Writes to ffmpeg's pipe with SIGPIPE blocked in this thread (and a pending one taken back): when ffmpeg
// has died the write fails with EPIPE and is reported, instead of the signal ending the whole kiosk.
bool write_pipe(FILE* pipe, const void* data, std::size_t size) {
  sigset_t pipe_only, old;
  sigemptyset(&pipe_only);
  sigaddset(&pipe_only, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_only, &old);
  const bool ok = std::fwrite(data, 1, size, pipe) == size;
  if (!ok && errno == EPIPE) {
    const timespec now{};
    sigtimedwait(&pipe_only, nullptr, &now);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return ok;
}

}  // namespace

bool have_ffmpeg() {
  static const bool found = std::system("command -v ffmpeg >/dev/null 2>&1") == 0;
  return found;
}

struct FrameWriter::Impl {
  std::filesystem::path path;
  enum Kind { Video, Single, Pattern, Folder } kind = Folder;
  cv::VideoWriter video;
  FILE* pipe = nullptr;  // ffmpeg's standard input, when it encodes
  std::string codec;
  cv::Size size;
};

FrameWriter::FrameWriter(const std::filesystem::path& path, double fps, cv::Size size, FrameWriterOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->size = size;
  std::string ext = path.extension().string();
  for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  std::string name = path.string();
  if (ext == ".mp4" || ext == ".avi" || ext == ".mkv" || ext == ".mov") {
    impl_->kind = Impl::Video;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    if (ext != ".avi" && have_ffmpeg()) {
      // cpu-independent: x264's SIMD macroblock-tree code (AVX-512 at least) reads memory it never wrote, so
      // without it the bitstream depends on what the heap held, which differs between runs. x264's canonical
      // code depends on the frames only. OpenCV's writer cannot be told so; hence the pipe.
      const std::string command = "ffmpeg -y -nostdin -loglevel error -f rawvideo -pix_fmt bgr24 -s " +
                                  std::to_string(size.width) + "x" + std::to_string(size.height) + " -r " +
                                  std::to_string(fps) + " -i - -c:v libx264 -preset " + options.preset + " -crf " +
                                  std::to_string(options.crf) + " -x264-params cpu-independent=1" +
                                  " -pix_fmt yuv420p -movflags +faststart " + shell_quoted(path);
      impl_->pipe = popen(command.c_str(), "w");
      if (!impl_->pipe) throw std::runtime_error("cannot start ffmpeg to write " + name);
      std::setvbuf(impl_->pipe, nullptr, _IONBF, 0);  // every frame goes out in write(), none at pclose
      impl_->codec = "H.264, ffmpeg";
      return;
    }
    for (const char* codec : {"avc1", "mp4v", "MJPG"}) {
      if (ext == ".avi" && std::string(codec) == "avc1") continue;
      impl_->video.open(name, cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]), fps, size, true);
      if (impl_->video.isOpened()) {
        impl_->codec = codec;
        break;
      }
    }
    if (!impl_->video.isOpened()) throw std::runtime_error("cannot open video " + name + " for writing (no usable codec)");
  } else if (name.find('%') != std::string::npos) {
    impl_->kind = Impl::Pattern;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  } else if (ext == ".png" || ext == ".jpg") {
    impl_->kind = Impl::Single;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  } else {
    impl_->kind = Impl::Folder;
    std::filesystem::create_directories(path);
  }
}

FrameWriter::~FrameWriter() {
  try {
    close();
  } catch (const std::exception&) {
    // close() reports it when called; a destructor only cleans up
  }
}

bool FrameWriter::is_video() const { return impl_->kind == Impl::Video; }

std::string FrameWriter::describe() const {
  switch (impl_->kind) {
    case Impl::Video: return "video " + impl_->path.string() + " (" + impl_->codec + ")";
    case Impl::Single: return "image " + impl_->path.string();
    case Impl::Pattern: return "PNG frames " + impl_->path.string();
    case Impl::Folder: return "PNG frames in " + impl_->path.string() + "/";
  }
  return {};
}

void FrameWriter::write(const cv::Mat& bgr) {
  if (bgr.size() != impl_->size) throw std::runtime_error("frame size differs from the writer's");
  std::string file;
  switch (impl_->kind) {
    case Impl::Video:
      if (impl_->pipe) {
        if (bgr.type() != CV_8UC3) throw std::runtime_error("frames for " + impl_->path.string() + " must be 8-bit BGR");
        const cv::Mat frame = bgr.isContinuous() ? bgr : bgr.clone();
        if (!write_pipe(impl_->pipe, frame.data, frame.total() * 3))
          throw std::runtime_error("ffmpeg stopped taking frames for " + impl_->path.string());
      } else {
        impl_->video.write(bgr);
      }
      ++frames_;
      return;
    case Impl::Single:
      if (frames_ > 0) throw std::runtime_error("more than one frame for the single image " + impl_->path.string());
      file = impl_->path.string();
      break;
    case Impl::Pattern: {
      // Only "%d" with an optional zero-padded width ("%05d") is expanded; other text is kept.
      std::string pattern = impl_->path.string();
      std::size_t at = pattern.find('%');
      std::size_t end = at + 1;
      while (end < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[end]))) ++end;
      if (end >= pattern.size() || pattern[end] != 'd') throw std::runtime_error("frame pattern " + pattern + " needs %d or %05d");
      int width = end > at + 1 ? std::stoi(pattern.substr(at + 1, end - at - 1)) : 0;
      std::string number = std::to_string(frames_);
      if (int(number.size()) < width) number.insert(0, std::size_t(width) - number.size(), '0');
      file = pattern.substr(0, at) + number + pattern.substr(end + 1);
      break;
    }
    case Impl::Folder: {
      char buf[32];
      std::snprintf(buf, sizeof buf, "frame_%05d.png", frames_);
      file = (impl_->path / buf).string();
      break;
    }
  }
  if (!cv::imwrite(file, bgr)) throw std::runtime_error("cannot write " + file);
  ++frames_;
}

void FrameWriter::close() {
  if (!impl_) return;
  if (impl_->video.isOpened()) impl_->video.release();
  if (impl_->pipe) {
    const int status = pclose(impl_->pipe);
    impl_->pipe = nullptr;
    if (status != 0) throw std::runtime_error("ffmpeg could not write " + impl_->path.string());
  }
}

std::string shell_quoted(const std::filesystem::path& p) {
  std::string s = "'";
  for (char c : p.string()) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

bool mux_audio(const std::filesystem::path& video, const std::filesystem::path& wav, std::string* error) {
  auto fail = [&](std::string why) {
    if (error) *error = std::move(why);
    return false;
  };
  if (!have_ffmpeg())
    return fail("no ffmpeg program: " + video.string() + " stays silent, its sound is " + wav.string());
  std::filesystem::path muxed = video;
  muxed.replace_filename(video.stem().string() + ".muxing" + video.extension().string());
  // apad + -shortest: the sound track ends with the pictures, however long the speech was.
  const std::string command = "ffmpeg -y -nostdin -loglevel error -i " + shell_quoted(video) + " -i " + shell_quoted(wav) +
                              " -map 0:v -map 1:a -c:v copy -c:a aac -b:a 96k -af apad -shortest " + shell_quoted(muxed);
  if (std::system(command.c_str()) != 0) {
    std::error_code ec;
    std::filesystem::remove(muxed, ec);
    return fail("ffmpeg could not mux " + wav.string() + " into " + video.string() + "; the video stays silent");
  }
  std::filesystem::rename(muxed, video);
  return true;
}

}  // namespace dubravka::render
