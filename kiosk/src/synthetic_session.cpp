#include "dubravka/kiosk/synthetic_session.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sndfile.h>

namespace dubravka::kiosk {
namespace {

// One drawn visitor's script, in seconds of the 24-second reference timeline.
struct Visitor {
  std::string area;
  double enter, in_place, leave, gone;           // walking in from the edge, standing, walking out
  std::vector<std::pair<double, double>> talks;  // speaking intervals
  cv::Scalar colour;
  double pitch_hz;
  int from_side;  // -1 comes from the left edge, +1 from the right edge
};

std::vector<Visitor> cast(double scale) {
  auto s = [&](double t) { return t * scale; };
  return {
      {"left", s(2), s(3), s(16), s(17), {{s(4), s(5.5)}, {s(12), s(13.5)}}, cv::Scalar(60, 90, 200), 140, -1},
      {"right", s(7), s(8), s(20), s(21), {{s(9.5), s(11)}, {s(18), s(19.5)}}, cv::Scalar(170, 120, 40), 210, +1},
  };
}

// Where the visitor's centre is at time t (x in pixels), or nullopt when out of view.
std::optional<double> position(const Visitor& v, const Rect& area, int width, double t) {
  const double stand = area.x + area.width / 2.0;
  const double outside = v.from_side < 0 ? -60.0 : width + 60.0;
  if (t < v.enter || t > v.gone) return std::nullopt;
  if (t < v.in_place) return outside + (stand - outside) * (t - v.enter) / (v.in_place - v.enter);
  if (t <= v.leave) return stand + 3.0 * std::sin(t * 1.7);  // small sway while standing
  return stand + (outside - stand) * (t - v.leave) / (v.gone - v.leave);
}

void draw_background(cv::Mat& img) {
  for (int y = 0; y < img.rows; ++y) {
    const double g = 150 + 60.0 * y / img.rows;
    img.row(y).setTo(cv::Scalar(g * 0.85, g * 0.9, g));
  }
  // Stone blocks of a city wall behind the visitors.
  for (int y = 0; y < img.rows / 2; y += 20)
    for (int x = (y / 20) % 2 * 15; x < img.cols; x += 30)
      cv::rectangle(img, cv::Rect(x, y, 28, 18), cv::Scalar(140, 160, 175), cv::FILLED);
}

void draw_visitor(cv::Mat& img, double x, const Visitor& v) {
  const int cx = static_cast<int>(std::lround(x));
  const int h = img.rows;
  cv::ellipse(img, cv::Point(cx, h * 70 / 100), cv::Size(h / 8, h * 3 / 10), 0, 0, 360, v.colour, cv::FILLED);
  cv::circle(img, cv::Point(cx, h * 30 / 100), h / 12, cv::Scalar(120, 160, 220), cv::FILLED);
}

void write_video(const std::filesystem::path& file, const SyntheticSessionOptions& o, const std::vector<Visitor>& cast,
                 const std::vector<UserArea>& areas, std::int64_t frames) {
  cv::VideoWriter writer(file.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), o.fps,
                         cv::Size(o.width, o.height));
  if (!writer.isOpened()) throw std::runtime_error("cannot write " + file.string() + " (OpenCV FFMPEG backend)");
  cv::RNG rng(o.seed);
  cv::Mat background(o.height, o.width, CV_8UC3);
  draw_background(background);
  for (std::int64_t i = 0; i < frames; ++i) {
    const double t = static_cast<double>(i) / o.fps;
    cv::Mat img = background.clone();
    for (const auto& v : cast) {
      auto area = std::find_if(areas.begin(), areas.end(), [&](const UserArea& a) { return a.name == v.area; });
      if (auto x = position(v, area->rect, o.width, t)) draw_visitor(img, *x, v);
    }
    cv::Mat noise(img.size(), CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, 4);  // sensor noise
    cv::Mat noisy;
    img.convertTo(noisy, CV_16SC3);
    noisy += noise;
    const double light = 1.0 + 0.03 * std::sin(t * 0.9);  // slow lighting drift
    noisy.convertTo(img, CV_8UC3, light);
    writer.write(img);
  }
}

// A voiced test signal: harmonics of the speaker's pitch under a syllable envelope.
double voice(const Visitor& v, double t) {
  for (const auto& [from, to] : v.talks) {
    if (t < from || t > to) continue;
    const double syllable = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * 4.0 * (t - from));
    const double edge = std::min({1.0, (t - from) / 0.05, (to - t) / 0.05});
    double s = 0;
    for (int k = 1; k <= 12; ++k) {
      const double f = k * v.pitch_hz * (1 + 0.03 * std::sin(2 * std::numbers::pi * 3 * t));
      const double formant = std::exp(-std::pow((f - 700) / 400, 2)) + 0.5 * std::exp(-std::pow((f - 1500) / 500, 2));
      s += (0.2 + formant) / k * std::sin(2 * std::numbers::pi * f * t);
    }
    return s * syllable * edge;
  }
  return 0;
}

void write_wav(const std::filesystem::path& file, const std::vector<short>& samples) {
  SF_INFO info{};
  info.samplerate = kSessionSampleRate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* sf = sf_open(file.c_str(), SFM_WRITE, &info);
  if (!sf) throw std::runtime_error("cannot write " + file.string() + ": " + sf_strerror(nullptr));
  sf_write_short(sf, samples.data(), static_cast<sf_count_t>(samples.size()));
  sf_close(sf);
}

void write_microphones(const std::filesystem::path& dir, const SyntheticSessionOptions& o,
                       const std::vector<Visitor>& cast) {
  const auto n = static_cast<std::size_t>(o.seconds * kSessionSampleRate);
  cv::RNG rng(o.seed + 1);
  for (const auto& mic : cast) {
    std::vector<short> samples(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / kSessionSampleRate;
      double s = 0;
      for (const auto& speaker : cast) {
        // The other visitor reaches this microphone 12 dB quieter and 2 ms later.
        const bool own = speaker.area == mic.area;
        s += (own ? 1.0 : 0.25) * voice(speaker, own ? t : t - 0.002);
      }
      s = s * 6000 + rng.gaussian(30);
      samples[i] = static_cast<short>(std::clamp(s, -32768.0, 32767.0));
    }
    write_wav(dir / ("mic_" + mic.area + ".wav"), samples);
  }
}

nlohmann::json expectations(const std::vector<Visitor>& cast, double seconds) {
  using nlohmann::json;
  json situations = json::array();
  for (const auto& v : cast) {
    situations.push_back({{"what", "arrival"}, {"area", v.area}, {"from_s", v.enter}, {"to_s", v.in_place + 0.5}});
    situations.push_back({{"what", "departure"}, {"area", v.area}, {"from_s", v.leave}, {"to_s", v.gone + 0.5}});
    for (const auto& [from, to] : v.talks)
      situations.push_back({{"what", "speech"}, {"area", v.area}, {"from_s", from}, {"to_s", to}});
  }
  // How many visitors stand there, once each change has settled for a second.
  const auto& a = cast[0];
  const auto& b = cast[1];
  situations.push_back({{"what", "users"}, {"count", 0}, {"from_s", 0.0}, {"to_s", a.enter}});
  situations.push_back({{"what", "users"}, {"count", 1}, {"from_s", a.in_place + 1}, {"to_s", b.enter}});
  situations.push_back({{"what", "users"}, {"count", 2}, {"from_s", b.in_place + 1}, {"to_s", a.leave}});
  situations.push_back({{"what", "users"}, {"count", 1}, {"from_s", a.gone + 1}, {"to_s", b.leave}});
  situations.push_back({{"what", "users"}, {"count", 0}, {"from_s", b.gone + 1}, {"to_s", seconds}});
  return {{"version", 1}, {"situations", situations}, {"actions", json::array()}};
}

}  // namespace

Session write_synthetic_session(const std::filesystem::path& dir, const SyntheticSessionOptions& o) {
  std::filesystem::create_directories(dir);
  const auto visitors = cast(o.seconds / 24.0);
  Session s;
  s.dir = std::filesystem::absolute(dir);
  s.file = s.dir / "session.json";
  s.name = s.dir.filename().string();
  s.description = "Synthetic: two drawn visitors arrive (left, then right), speak a voiced test signal and leave.";
  s.start = *parse_iso8601("2026-12-13T10:00:00Z");
  s.duration = from_seconds(o.seconds);
  CameraSpec cam;
  cam.id = "front";
  cam.file = s.dir / "camera_front.mp4";
  cam.fps = o.fps;
  cam.width = o.width;
  cam.height = o.height;
  cam.areas = {{"left", Rect{0, 0, o.width / 2, o.height}}, {"right", Rect{o.width / 2, 0, o.width - o.width / 2, o.height}}};
  s.cameras.push_back(cam);
  for (const char* area : {"left", "right"})
    s.microphones.push_back(MicrophoneSpec{std::string(area), s.dir / ("mic_" + std::string(area) + ".wav"),
                                           kSessionSampleRate, area, {}, 0});
  s.expected = SessionExpectations{s.dir / "expected.json", {}, {}};

  write_video(cam.file, o, visitors, cam.areas, static_cast<std::int64_t>(std::llround(o.seconds * o.fps)));
  write_microphones(s.dir, o, visitors);
  std::ofstream(s.dir / "expected.json") << expectations(visitors, o.seconds).dump(2) << "\n";
  std::ofstream(s.file) << session_to_json(s).dump(2) << "\n";
  return load_session(s.dir);
}

}  // namespace dubravka::kiosk
