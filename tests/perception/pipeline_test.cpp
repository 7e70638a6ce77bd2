// The whole pipeline on recorded sessions and clips: arrival and departure within 0.5 s of the ground
// truth, the user count right after 1 s of stability, attention when a visitor turns away, and the
// `dubravka perceive` command on good and bad input.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <memory>

#include <opencv2/imgproc.hpp>

#include "clip.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/session_reader.hpp"
#include "dubravka/perception/camera.hpp"
#include "dubravka/perception/pipeline.hpp"
#include "dubravka/perception/user_areas.hpp"

using namespace dubravka;
using namespace dubravka::perception;

namespace {

std::shared_ptr<const LandmarkModel> model() {
  static auto m = std::make_shared<const LandmarkModel>();
  return m;
}

struct Observed {
  std::vector<std::pair<double, Users>> users;           // every Users message, seconds from the start
  std::vector<std::pair<double, int>> counts;            // the count after every frame
  std::vector<std::pair<double, FaceOrientation>> faces;
};

// Plays a frame source through the bus: CameraRunner -> pipeline -> collector.
Observed perceive(std::unique_ptr<FrameSource> source, const std::vector<UserArea>& areas, TimePoint start,
                  VirtualClock& clock, bool faces = true, bool follow = true) {
  LocalBus bus;
  PipelineConfig config;
  config.faces = faces;
  PerceptionPipeline pipeline("front", areas, config, faces ? model() : nullptr);
  Observed seen;
  SubscribeOptions o;
  o.delivery = Delivery::Inline;
  auto users = bus.subscribe(std::string(Users::kType), [&](const Message& m) {
    seen.users.emplace_back(to_seconds(m.origin - start), *m.get<Users>());
  }, o);
  auto face_sub = bus.subscribe(std::string(FaceOrientation::kType), [&](const Message& m) {
    seen.faces.emplace_back(to_seconds(m.origin - start), *m.get<FaceOrientation>());
  }, o);
  auto frames = bus.subscribe(std::string(VideoFrame::kType), [&](const Message& m) {
    const auto* f = m.get<VideoFrame>();
    pipeline.publish(pipeline.process(f->image, m.origin), m.origin, bus, clock);
    seen.counts.emplace_back(to_seconds(m.origin - start), pipeline.users().count);
  }, o);
  CameraRunnerOptions ro;
  if (follow) ro.follow = &clock;
  CameraRunner runner(std::move(source), bus, clock, ro);
  runner.run();
  bus.shutdown();
  return seen;
}

std::vector<double> event_times(const Observed& o, const std::string& event, const std::string& area) {
  std::vector<double> out;
  for (const auto& [t, u] : o.users)
    if (u.event == event && u.area == area) out.push_back(t);
  return out;
}

// Every frame where the true count has held for 1 s, and holds for the 0.5 s that detection may lag
// or lead, must show the true count.
void expect_counts(const Observed& o, const std::function<int(double)>& truth, double stability = 1.0, double slack = 0.5) {
  int checked = 0, wrong = 0;
  for (const auto& [t, count] : o.counts) {
    const int want = truth(t);
    bool stable = true;
    for (double u = t - stability; u <= t + slack && stable; u += 0.01) stable = truth(std::max(0.0, u)) == want;
    if (!stable) continue;
    ++checked;
    if (count != want) {
      ++wrong;
      ADD_FAILURE() << "at " << t << " s the count is " << count << ", truly " << want;
      if (wrong > 5) return;
    }
  }
  EXPECT_GT(checked, 0);
}

}  // namespace

TEST(Pipeline, BundledSyntheticSession) {
  const Session s = load_session(std::filesystem::path(DUBRAVKA_TEST_DATA) / ".." / "recorded_sessions" / "synthetic_two_visitors");
  VirtualClock clock(s.start);
  const Observed o = perceive(make_session_source(s, "front", clock), s.cameras[0].areas, s.start, clock, true, false);
  // expected.json: an arrival or departure within each window (plus the 0.5 s the issue allows).
  for (const auto& e : s.expected->situations) {
    if (e.what != "arrival" && e.what != "departure") continue;
    const std::string area = e.attributes.at("area");
    const auto times = event_times(o, e.what, area);
    ASSERT_EQ(times.size(), 1u) << e.what << " " << area;
    EXPECT_GE(times[0], to_seconds(e.from) - 0.5) << e.what << " " << area;
    EXPECT_LE(times[0], to_seconds(e.to) + 0.5) << e.what << " " << area;
  }
  // And the counts of the "users" windows.
  for (const auto& e : s.expected->situations) {
    if (e.what != "users") continue;
    const int want = e.attributes.at("count");
    for (const auto& [t, count] : o.counts)
      if (t >= to_seconds(e.from) && t <= to_seconds(e.to)) {
        EXPECT_EQ(count, want) << "at " << t << " s";
      }
  }
}

TEST(Pipeline, VisitorsWalkInTurnAwayAndLeave) {
  test::ClipSpec spec;
  spec.seconds = 16;
  spec.fps = 10;
  test::Walker a;
  a.face = test::face_photo();
  a.enter = 1.0, a.stand = 2.2, a.leave = 11.0, a.gone = 12.2, a.stand_x = 170, a.from_side = -1;
  a.turned = {{6.0, 8.0}};  // turns their back to the camera for two seconds
  test::Walker b = a;
  cv::flip(a.face, b.face, 1);
  b.colour = cv::Scalar(150, 110, 40);
  b.enter = 3.0, b.stand = 4.2, b.leave = 13.0, b.gone = 14.2, b.stand_x = 470, b.from_side = 1, b.turned = {};
  spec.walkers = {a, b};
  const auto file = test::write_clip(test::temp_dir("walk") / "walk.mp4", spec);
  FileOptions fo;
  fo.start = TimePoint(std::chrono::seconds(1'000'000));
  VirtualClock clock(fo.start);
  const auto areas = default_areas(spec.width, spec.height);
  const Observed o = perceive(make_file_source("front", file, fo), areas, fo.start, clock);

  for (std::size_t k = 0; k < 2; ++k) {
    const std::string area = k == 0 ? "left" : "right";
    const auto [in, out] = test::crossing_times(spec.walkers[k], spec, areas[k].rect.x, areas[k].rect.x + areas[k].rect.width);
    const auto arrivals = event_times(o, "arrival", area), departures = event_times(o, "departure", area);
    ASSERT_EQ(arrivals.size(), 1u) << area;
    ASSERT_EQ(departures.size(), 1u) << area;
    EXPECT_NEAR(arrivals[0], in, 0.5) << area;
    EXPECT_NEAR(departures[0], out, 0.5) << area;
  }
  expect_counts(o, [&](double t) {
    int n = 0;
    for (std::size_t k = 0; k < 2; ++k) {
      const auto [in, out] = test::crossing_times(spec.walkers[k], spec, areas[k].rect.x, areas[k].rect.x + areas[k].rect.width);
      n += t >= in && t < out;
    }
    return n;
  });
  // The left visitor: at the agent, away while turned (still counted), at the agent again.
  std::vector<std::pair<double, std::string>> left_attention;
  for (const auto& [t, u] : o.users)
    if (u.area == "left" && (u.event == "attention" || u.event == "arrival")) left_attention.emplace_back(t, u.users[0].attention);
  bool agent_before = false, away = false, agent_after = false;
  for (const auto& [t, att] : left_attention) {
    if (t < 6 && att == "agent") agent_before = true;
    if (t > 6 && t < 8.5 && att == "away") away = true;
    if (t > 8 && att == "agent") agent_after = true;
  }
  EXPECT_TRUE(agent_before && away && agent_after);
  // Faces keep their areas.
  for (const auto& [t, f] : o.faces)
    if (t > 5 && t < 10.5) {
      EXPECT_EQ(f.area, f.x + f.width / 2 < 320 ? "left" : "right");
    }
}

// Rendered visitor characters (tests/data/rendered_visitors, made by bench/perception/perception_clip):
// two walk in, stand, turn to each other for two seconds, look back and leave.
TEST(Pipeline, RenderedVisitorsClip) {
  const auto dir = std::filesystem::path(DUBRAVKA_TEST_DATA) / ".." / "data" / "rendered_visitors";
  std::ifstream in(dir / "truth.json");
  ASSERT_TRUE(in) << "missing " << (dir / "truth.json");
  const auto truth = nlohmann::json::parse(in);
  FileOptions fo;
  fo.start = TimePoint(std::chrono::seconds(1'000'000));
  VirtualClock clock(fo.start);
  const auto areas = default_areas(640, 480);
  const Observed o = perceive(make_file_source("front", dir / truth["video"].get<std::string>(), fo), areas, fo.start, clock);
  ASSERT_FALSE(o.counts.empty());
  for (const auto& v : truth["visitors"]) {
    const std::string area = v["area"];
    const auto arrivals = event_times(o, "arrival", area), departures = event_times(o, "departure", area);
    ASSERT_EQ(arrivals.size(), 1u) << area;
    ASSERT_EQ(departures.size(), 1u) << area;
    EXPECT_NEAR(arrivals[0], v["arrival"].get<double>(), 0.5) << area;
    EXPECT_NEAR(departures[0], v["departure"].get<double>(), 0.5) << area;
  }
  expect_counts(o, [&](double t) {
    int n = 0;
    for (const auto& v : truth["visitors"]) n += t >= v["arrival"].get<double>() && t < v["departure"].get<double>();
    return n;
  });
  // Each visitor is seen at the agent while facing the camera before turning to the other visitor.
  for (const auto& v : truth["visitors"]) {
    const std::string area = v["area"];
    const double turn = v["turned_to_other"][0].get<double>();
    bool agent = false;
    for (const auto& [t, u] : o.users)
      for (const auto& user : u.users)
        if (user.area == area && t < turn && user.attention == "agent") agent = true;
    EXPECT_TRUE(agent) << area;
  }
}

TEST(Pipeline, BlackFramesAndAVanishingCameraDoNotLoseTheUsers) {
  test::ClipSpec spec;
  spec.seconds = 10;
  test::Walker a;
  a.face = test::face_photo();
  a.enter = 0.5, a.stand = 1.5, a.leave = 100, a.gone = 101, a.stand_x = 170;
  spec.walkers = {a};
  const cv::Mat bg = test::clip_background(640, 480);
  PerceptionPipeline pipeline("front", default_areas(640, 480), PipelineConfig{}, model());
  std::vector<Users> events;
  for (int i = 0; i < spec.seconds * spec.fps; ++i) {
    const double t = i / spec.fps;
    cv::Mat img = test::render_clip_frame(spec, t, bg);
    if (t > 4 && t < 6) img.setTo(cv::Scalar(0, 0, 0));
    if (t > 7 && t < 8) continue;  // the camera delivers nothing for a second
    for (auto& u : pipeline.process(img, TimePoint{} + from_seconds(t)).users) events.push_back(u);
  }
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events[0].event, "arrival");
  // Then at most the attention the face brings; no departure, no second arrival.
  for (std::size_t i = 1; i < events.size(); ++i) EXPECT_EQ(events[i].event, "attention");
  EXPECT_EQ(pipeline.users().count, 1);
  EXPECT_EQ(pipeline.users().users[0].attention, "agent");
}

// ---- the command line ------------------------------------------------------------------------

namespace {

std::pair<int, std::string> run_command(const std::string& args) {
  const std::string cmd = std::string(DUBRAVKA_DUBRAVKA_EXE) + " " + args + " 2>&1";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, ""};
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

}  // namespace

TEST(PerceiveCommand, SessionPrintsJsonLines) {
  const auto session = std::filesystem::path(DUBRAVKA_TEST_DATA) / ".." / "recorded_sessions" / "synthetic_two_visitors";
  const auto annotated = test::temp_dir("cli") / "annotated.mp4";
  auto [code, out] = run_command("perceive --session " + session.string() + " --changes --no-faces --annotate " + annotated.string());
  ASSERT_EQ(code, 0) << out;
  int users = 0;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] != '{') continue;
    const auto j = nlohmann::json::parse(line);
    ASSERT_TRUE(j.contains("time") && j.contains("type") && j.contains("area") && j.contains("values")) << line;
    if (j["type"] == "input.users") ++users;
  }
  EXPECT_EQ(users, 4);  // two arrivals, two departures
  EXPECT_TRUE(std::filesystem::exists(annotated));
  EXPECT_GT(std::filesystem::file_size(annotated), 1000u);
}

TEST(PerceiveCommand, BadInputGivesClearMessages) {
  auto [code, out] = run_command("perceive --video /nonexistent/clip.mp4");
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("no such file: /nonexistent/clip.mp4"), std::string::npos) << out;

  const auto dir = test::temp_dir("cli_bad");
  {
    std::ofstream f(dir / "corrupt.mp4", std::ios::binary);
    for (int i = 0; i < 5000; ++i) f.put(static_cast<char>((i * 7919) % 256));
  }
  std::tie(code, out) = run_command("perceive --video " + (dir / "corrupt.mp4").string());
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("cannot"), std::string::npos) << out;

  std::tie(code, out) = run_command("perceive --session " + dir.string());
  EXPECT_EQ(code, 2);

  const auto clip = test::temp_dir("cli_areas") / "c.mp4";
  test::ClipSpec spec;
  spec.seconds = 1;
  test::write_clip(clip, spec);
  std::tie(code, out) = run_command("perceive --no-faces --video " + clip.string() + " --areas 'left=0,0,900,480'");
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("not inside the 640x480 frame"), std::string::npos) << out;

  // An absent camera: reported, retried, and the command ends when asked to.
  std::tie(code, out) = run_command("perceive --no-faces --camera v4l2:/dev/video_dubravka_absent --seconds 1.5 --retry-max 1");
  EXPECT_NE(out.find("no camera at /dev/video_dubravka_absent"), std::string::npos) << out;
  EXPECT_NE(out.find("\"state\":\"failed\""), std::string::npos) << out;
  EXPECT_EQ(code, 2);
}
