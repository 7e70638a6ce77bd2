// The renderer as its own process (`dubravka component render`): her poses and voice from the kiosk's
// MQTT bus into an mp4, beside a split replay of a bundled session or started by `replay --split --out`.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <future>
#include <string>

#include "broker.hpp"
#include "cli_support.hpp"

namespace dubravka {
namespace {

using testing::Broker;
using test::run;
using test::run_command;

const std::string kSession = std::string(DUBRAVKA_TEST_DATA) + "/recorded_sessions/welcome_second_visitor";
constexpr double kSessionSeconds = 52.04;  // its replay's session time ("over 52.04 s of session time")
// A small, slow video: these tests prove the wiring (who draws, how long, her voice), not the picture, and
// drawing 52 s at 640x360 and 25 frames/s cost each of them about 25 CPU seconds on llvmpipe. The size and
// rate are checked in the video, so they also prove that --size and --fps reach the render component.
const std::string kVideoOptions = " --size 160x90 --fps 5";

std::filesystem::path scratch(const std::string& name) {
  // With the process id: another checkout's tests may run beside these on the same machine.
  auto dir = std::filesystem::temp_directory_path() / ("dubravka-render-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

double number_after(const std::string& text, const std::string& key) {
  const auto at = text.find(key);
  return at == std::string::npos ? -1000 : std::stod(text.substr(at + key.size()));
}

// The video lasts about the session at kVideoOptions' size and rate, has a sound track, and her voice is heard in it.
void expect_video_of_the_session(const std::filesystem::path& video) {
  ASSERT_TRUE(std::filesystem::exists(video));
  const auto picture = run_command("ffprobe -v error -select_streams v:0 -show_entries stream=width,height,r_frame_rate -of csv=p=0 " +
                                   video.string());
  ASSERT_EQ(picture.status, 0) << picture.output;
  EXPECT_EQ(picture.output.substr(0, picture.output.find_last_not_of(" \n") + 1), "160,90,5/1") << picture.output;
  const auto duration = run_command("ffprobe -v error -show_entries format=duration -of csv=p=0 " + video.string());
  ASSERT_EQ(duration.status, 0) << duration.output;
  EXPECT_NEAR(std::stod(duration.output), kSessionSeconds, 1.0);
  const auto streams = run_command("ffprobe -v error -show_entries stream=codec_type -of csv=p=0 " + video.string());
  EXPECT_NE(streams.output.find("video"), std::string::npos) << streams.output;
  ASSERT_NE(streams.output.find("audio"), std::string::npos) << streams.output;
  const auto volume = run_command("ffmpeg -hide_banner -nostats -i " + video.string() + " -map 0:a -af volumedetect -f null - 2>&1");
  ASSERT_EQ(volume.status, 0) << volume.output;
  // espeak-ng's voice peaks near full scale; silence is -91 dB.
  EXPECT_GT(number_after(volume.output, "max_volume:"), -20.0) << volume.output;
  EXPECT_GT(number_after(volume.output, "mean_volume:"), -50.0) << volume.output;
}

TEST(MqttRender, ARenderBesideASplitReplayWritesTheSessionWithHerVoice) {
  Broker broker;
  const std::string bus = broker.url("render-beside");
  const auto dir = scratch("beside");
  const auto video = dir / "kiosk.mp4";
  auto render = std::async(std::launch::async,
                           [&] { return run("component render --bus " + bus + " --out " + video.string() + kVideoOptions); });
  const auto replay = run("replay " + kSession + " --quick --split --bus " + bus);
  ASSERT_EQ(replay.status, 0) << replay.output;
  ASSERT_EQ(render.wait_for(std::chrono::seconds(120)), std::future_status::ready);
  const auto r = render.get();
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("with her voice"), std::string::npos) << r.output;
  expect_video_of_the_session(video);
  std::filesystem::remove_all(dir);
}

// replay --split --out: render is a fourth supervised component, and the inputs wait for its ready.
TEST(MqttRender, ReplaySplitOutStartsTheRenderComponent) {
  const auto dir = scratch("replay");
  const auto video = dir / "kiosk.mp4";
  const auto replay = run("replay " + kSession + " --quick --split --out " + video.string() + kVideoOptions);
  ASSERT_EQ(replay.status, 0) << replay.output;
  EXPECT_NE(replay.output.find("components dialogue, realizer, render, inputs as processes"), std::string::npos) << replay.output;
  EXPECT_NE(replay.output.find("with her voice"), std::string::npos) << replay.output;
  EXPECT_NE(replay.output.find("split: dialogue, realizer, inputs as processes"), std::string::npos) << replay.output;
  expect_video_of_the_session(video);
  std::filesystem::remove_all(dir);
}

// run --split draws her as the one-process run does: into the video, by the render component.
TEST(MqttRender, RunSplitDrawsHerIntoTheVideo) {
  const auto dir = scratch("run");
  const auto video = dir / "kiosk.mp4";
  const auto r = run("run --split --headless --speed 0 --session " + kSession + " --out " + video.string() + kVideoOptions + " --log " +
                     (dir / "events.jsonl").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("components dialogue, realizer, render, inputs as processes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Dubravka seen and heard: " + video.string()), std::string::npos) << r.output;
  expect_video_of_the_session(video);
  std::filesystem::remove_all(dir);
}

// A bus that cannot be used: the same message as every other component's, exit 2.
TEST(MqttRender, ABadBusIsNamedAsForTheOtherComponents) {
  const auto render = run("component render --bus bogus://x --out /nonexistent/kiosk.mp4");
  const auto realizer = run("component realizer --bus bogus://x");
  EXPECT_EQ(render.status, 2) << render.output;
  EXPECT_EQ(realizer.status, 2) << realizer.output;
  std::string expected = realizer.output;
  expected.replace(expected.find("realizer"), 8, "render");
  EXPECT_EQ(render.output, expected);
  EXPECT_NE(render.output.find("dubravka component render: --bus: bad bus address 'bogus://x'"), std::string::npos)
      << render.output;
}

}  // namespace
}  // namespace dubravka
