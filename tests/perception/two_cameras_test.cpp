// A two-camera session replayed through the kiosk's input stages (issue 17, item 2). Made at test time:
// two rendered visitor characters over a real photo, seen by a wide camera (both areas) and by a near
// camera beside it that sees only the right area and stops (its video ends) while the right visitor is
// still there. 5 frames a second at 320x240, motion only, so it takes seconds.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "clip.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/session.hpp"
#include "dubravka/core/session_reader.hpp"
#include "dubravka/kiosk/kiosk_inputs.hpp"
#include "dubravka/render/visitor.hpp"
#include "rendered_faces.hpp"

using namespace dubravka;

namespace {

constexpr double kFps = 5, kSeconds = 12, kNearEnds = 6;
constexpr int kW = 320, kH = 240;

struct Walk {
  double enter, stand, leave, gone;  // seconds
  float stand_x, out_x;              // metres
};
const Walk kRight{1.0, 2.5, 100, 101, 0.7f, 2.3f};    // stays to the end
const Walk kLeft{3.0, 4.5, 8.0, 9.5, -0.7f, -2.3f};

std::optional<float> x_at(const Walk& w, double t) {
  if (t < w.enter || t >= w.gone) return std::nullopt;
  if (t < w.stand) return static_cast<float>(w.out_x + (w.stand_x - w.out_x) * (t - w.enter) / (w.stand - w.enter));
  if (t < w.leave) return w.stand_x;
  return static_cast<float>(w.stand_x + (w.out_x - w.stand_x) * (t - w.leave) / (w.gone - w.leave));
}

// Writes one camera's video; the near camera stands 1 m closer, in front of the right area.
void write_camera(const std::filesystem::path& file, bool near, int frames, const cv::Mat& plate,
                  const std::vector<std::filesystem::path>& characters, render::VisitorRenderer& renderer) {
  cv::VideoWriter out(file.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), kFps, cv::Size(kW, kH));
  ASSERT_TRUE(out.isOpened()) << file;
  std::map<std::string, cv::Mat> cache;
  cv::RNG rng(near ? 11 : 5);
  for (int i = 0; i < frames; ++i) {
    const double t = i / kFps;
    render::VisitorScene scene;
    scene.size = {kW, kH};
    scene.background = plate;
    if (near) scene.camera.position = {0.7f, 1.6f, 1.5f}, scene.camera.target = {0.7f, 1.6f, 0.0f};
    std::string key;
    for (int v = 0; v < 2; ++v) {
      const auto x = x_at(v == 0 ? kRight : kLeft, t);
      if (!x) continue;
      render::VisitorPlacement p;
      p.character = characters[static_cast<std::size_t>(v) % characters.size()];
      p.position = {*x, 0.0f, 0.0f};
      scene.visitors.push_back(p);
      key += cv::format("%d:%.3f ", v, *x);
    }
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, scene.visitors.empty() ? plate.clone() : renderer.render(scene)).first;
    cv::Mat img;
    it->second.convertTo(img, CV_16SC3);
    cv::Mat noise(img.size(), CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, 3);
    img += noise;
    img.convertTo(img, CV_8UC3);
    out.write(img);
  }
}

struct Seen {
  double t;
  std::string source;
  Users users;
};

}  // namespace

TEST(TwoCameras, AVisitorSeenByBothIsOneUserAndACameraThatStopsLeavesTheOtherWorking) {
  const cv::Mat photo = cv::imread("/usr/share/doc/opencv-doc/examples/data/building.jpg", cv::IMREAD_COLOR);
  const auto characters = perception::test::visitor_characters();
  ASSERT_TRUE(!photo.empty() && !characters.empty()) << "needs opencv-doc's building.jpg and the shared visitor characters";
  cv::Mat plate;
  cv::resize(photo, plate, cv::Size(kW, kH), 0, 0, cv::INTER_AREA);

  const auto dir = perception::test::temp_dir("two_cameras");
  {
    render::VisitorRenderer renderer;
    write_camera(dir / "camera_wide.avi", false, static_cast<int>(kSeconds * kFps), plate, characters, renderer);
    write_camera(dir / "camera_near.avi", true, static_cast<int>(kNearEnds * kFps), plate, characters, renderer);
  }
  nlohmann::json session = {
      {"format", "dubravka-session"}, {"version", 1}, {"name", "two_cameras"}, {"start_time", "2026-12-21T10:00:00Z"},
      {"duration_s", kSeconds},
      {"cameras",
       {{{"id", "wide"}, {"file", "camera_wide.avi"}, {"fps", kFps}, {"width", kW}, {"height", kH},
         {"areas", {{"left", {0, 0, kW / 2, kH}}, {"right", {kW / 2, 0, kW / 2, kH}}}}},
        {{"id", "near"}, {"file", "camera_near.avi"}, {"fps", kFps}, {"width", kW}, {"height", kH},
         {"areas", {{"right", {0, 0, kW, kH}}}}}}}};
  std::ofstream(dir / "session.json") << session.dump(2);
  const Session s = load_session(dir);
  ASSERT_EQ(s.cameras.size(), 2u);

  VirtualClock clock(s.start);
  LocalBus bus;
  kiosk::KioskInputOptions options;
  options.faces = false;
  options.asr = false;
  kiosk::KioskInputs inputs(bus, clock, s.cameras, s.microphones, options);
  std::vector<Seen> users;
  std::vector<std::pair<double, SourceStatus>> status;
  SubscribeOptions inline_delivery;
  inline_delivery.delivery = Delivery::Inline;
  auto sub_users = bus.subscribe(std::string(Users::kType), [&](const Message& m) {
    if (const auto* u = m.get<Users>()) users.push_back({to_seconds(m.origin - s.start), m.source, *u});
  }, inline_delivery);
  auto sub_status = bus.subscribe(std::string(SourceStatus::kType), [&](const Message& m) {
    if (const auto* st = m.get<SourceStatus>()) status.emplace_back(to_seconds(m.origin - s.start), *st);
  }, inline_delivery);
  const ReplayStats stats = replay_session(s, bus, clock, {});
  inputs.finish();
  EXPECT_EQ(stats.frames, static_cast<std::int64_t>((kSeconds + kNearEnds) * kFps));

  std::string trace;
  for (const auto& u : users) trace += cv::format("%.1f %s %s %s count %d; ", u.t, u.source.c_str(), u.users.event.c_str(), u.users.area.c_str(), u.users.count);
  SCOPED_TRACE(trace);
  // The stop is on the bus.
  bool near_stopped = false;
  for (const auto& [t, st] : status)
    if (st.device == "camera.near" && st.state == SourceStatus::State::Ended) {  // braces: EXPECT is an if
      near_stopped = true;
      EXPECT_NEAR(t, kNearEnds, 0.5);
    }
  EXPECT_TRUE(near_stopped);
  // One picture of the users, from the fusion across both cameras.
  std::map<std::string, int> arrivals, departures;
  for (const auto& u : users) {
    EXPECT_EQ(u.source, "users") << "only the fused users reach the bus";
    EXPECT_LE(u.users.count, 2);
    if (u.users.event == "arrival") ++arrivals[u.users.area];
    if (u.users.event == "departure") ++departures[u.users.area];
    EXPECT_EQ(u.users.users.size(), 2u) << "both areas in every message";
    for (const auto& one : u.users.users) {
      if (one.area == "right" && u.t > kRight.stand + 0.5) {
        EXPECT_TRUE(one.present) << "the right visitor is seen all along, at " << u.t << " s";
      }
    }
  }
  EXPECT_EQ(arrivals["right"], 1) << "seen by both cameras, she is one user";
  EXPECT_EQ(departures["right"], 0) << "the near camera stopped, the wide one still sees her";
  EXPECT_EQ(arrivals["left"], 1);
  EXPECT_EQ(departures["left"], 1);
  ASSERT_FALSE(users.empty());
  EXPECT_EQ(users.back().users.count, 1);
  for (const auto& u : users) {
    if (u.users.event == "arrival" && u.users.area == "right") {
      EXPECT_LT(u.t, kRight.stand + 0.5);
    }
    if (u.users.event == "arrival" && u.users.area == "left") {
      EXPECT_GT(u.t, kLeft.enter);
      EXPECT_LT(u.t, kLeft.stand + 0.5);
    }
    if (u.users.event == "departure" && u.users.area == "left") {
      EXPECT_GT(u.t, kLeft.leave);
      EXPECT_LT(u.t, kLeft.gone + 1.0);
    }
  }
}
