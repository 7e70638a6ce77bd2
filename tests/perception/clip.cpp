#include "clip.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace dubravka::perception::test {

std::filesystem::path data_dir() { return std::filesystem::path(DUBRAVKA_TEST_DATA) / "data"; }

namespace {
// The scratch folders of this process, removed when it exits (the tests leave nothing in /tmp).
struct ScratchFolders {
  std::vector<std::filesystem::path> dirs;
  ~ScratchFolders() {
    std::error_code ec;
    for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
  }
};
ScratchFolders& scratch() {
  static ScratchFolders folders;
  return folders;
}
}  // namespace

std::filesystem::path temp_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("dubravka_perception_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto& s = scratch();
  if (std::find(s.dirs.begin(), s.dirs.end(), dir) == s.dirs.end()) s.dirs.push_back(dir);
  return dir;
}

cv::Mat face_photo() {
  cv::Mat m = cv::imread((data_dir() / "astronaut_face.jpg").string(), cv::IMREAD_COLOR);
  if (m.empty()) throw std::runtime_error("missing tests/perception/data/astronaut_face.jpg");
  return m;
}

std::optional<double> walker_x(const Walker& w, const ClipSpec& spec, double t) {
  const double outside = w.from_side < 0 ? -spec.head_width * 1.2 : spec.width + spec.head_width * 1.2;
  if (t < w.enter || t > w.gone) return std::nullopt;
  if (t < w.stand) return outside + (w.stand_x - outside) * (t - w.enter) / (w.stand - w.enter);
  if (t <= w.leave) return w.stand_x + 4.0 * std::sin(t * 2.1);  // a little sway while standing
  return w.stand_x + (outside - w.stand_x) * (t - w.leave) / (w.gone - w.leave);
}

std::pair<double, double> crossing_times(const Walker& w, const ClipSpec& spec, int x0, int x1) {
  double in = -1, out = -1;
  bool inside = false;
  for (double t = 0; t <= spec.seconds; t += 0.001) {
    const auto x = walker_x(w, spec, t);
    const bool now = x && *x >= x0 && *x < x1;
    if (now && !inside && in < 0) in = t;
    if (!now && inside) out = t;
    inside = now;
  }
  return {in, out};
}

cv::Mat clip_background(int width, int height) {
  cv::Mat photo = cv::imread("/usr/share/doc/opencv-doc/examples/data/building.jpg", cv::IMREAD_COLOR);
  cv::Mat bg;
  if (!photo.empty()) {
    cv::resize(photo, bg, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    bg = bg * 0.8 + cv::Scalar(30, 30, 30);
  } else {
    bg = cv::Mat(height, width, CV_8UC3, cv::Scalar(150, 160, 170));
    for (int y = 0; y < height; y += 24)
      for (int x = (y / 24) % 2 * 18; x < width; x += 36) cv::rectangle(bg, cv::Rect(x, y, 34, 22), cv::Scalar(130, 145, 160), cv::FILLED);
  }
  return bg;
}

cv::Mat render_clip_frame(const ClipSpec& spec, double t, const cv::Mat& background) {
  cv::Mat img = background.clone();
  for (const auto& w : spec.walkers) {
    const auto x = walker_x(w, spec, t);
    if (!x) continue;
    const int cx = static_cast<int>(std::lround(*x));
    const int hw = spec.head_width;
    const int hh = w.face.empty() ? hw : hw * w.face.rows / w.face.cols;
    const int top = spec.height / 8;
    // The body: a textured coat below the head.
    const cv::Rect body(cx - hw, top + hh - hh / 8, 2 * hw, spec.height - top - hh + hh / 8);
    cv::Mat coat(body.size(), CV_8UC3, w.colour);
    for (int y = 0; y < coat.rows; y += 16) cv::line(coat, {0, y}, {coat.cols, y + 8}, w.colour * 0.6, 3);
    const cv::Rect inside = body & cv::Rect(0, 0, img.cols, img.rows);
    if (!inside.empty()) coat(cv::Rect(inside.x - body.x, inside.y - body.y, inside.width, inside.height)).copyTo(img(inside));
    // The head: the face photo, or the back of a head when turned away.
    bool turned = false;
    for (const auto& [a, b] : w.turned) turned |= t >= a && t < b;
    const cv::Rect head(cx - hw / 2, top, hw, hh);
    cv::Mat h;
    if (turned || w.face.empty()) {
      h = cv::Mat(head.size(), CV_8UC3, cv::Scalar(40, 60, 90));
      cv::ellipse(h, cv::Point(hw / 2, hh / 2), cv::Size(hw * 2 / 5, hh * 9 / 20), 0, 0, 360, cv::Scalar(30, 40, 55), cv::FILLED);
    } else {
      cv::resize(w.face, h, head.size(), 0, 0, cv::INTER_AREA);
    }
    const cv::Rect hin = head & cv::Rect(0, 0, img.cols, img.rows);
    if (!hin.empty()) h(cv::Rect(hin.x - head.x, hin.y - head.y, hin.width, hin.height)).copyTo(img(hin));
  }
  return img;
}

std::filesystem::path write_clip(const std::filesystem::path& file, const ClipSpec& spec) {
  cv::VideoWriter writer(file.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), spec.fps,
                         cv::Size(spec.width, spec.height));
  if (!writer.isOpened()) throw std::runtime_error("cannot write " + file.string());
  const cv::Mat bg = clip_background(spec.width, spec.height);
  cv::RNG rng(spec.seed);
  const int n = static_cast<int>(std::lround(spec.seconds * spec.fps));
  for (int i = 0; i < n; ++i) {
    cv::Mat img = render_clip_frame(spec, i / spec.fps, bg);
    cv::Mat noise(img.size(), CV_16SC3), noisy;
    rng.fill(noise, cv::RNG::NORMAL, 0, spec.noise);
    img.convertTo(noisy, CV_16SC3);
    noisy += noise;
    noisy.convertTo(img, CV_8UC3);
    writer.write(img);
  }
  return file;
}

}  // namespace dubravka::perception::test
