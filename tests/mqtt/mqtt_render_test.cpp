// The renderer as its own process (`dubravka component render`): her poses and voice from the kiosk's
// MQTT bus into an mp4, beside a split replay of a bundled session or started by `replay --split --out`.
#include <gtest/gtest.h>

#include <sndfile.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <future>
#include <string>
#include <vector>

#include "broker.hpp"
#include "cli_support.hpp"
#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/message_registry.hpp"
#include "dubravka/core/session.hpp"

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

// A visitor cuts in ("Excuse me, ...") during the Stradun stop: her line pauses while he speaks and is then
// replaced by "Sorry, I did not understand you". The render process's sound track (the WAV beside the
// video) follows what was played: silent from the pause (plus what was sent ahead, 0.25 s) to her next
// line, as the one-process kiosk's is; before, it played the whole line on under the visitor.
TEST(MqttRender, ASplitReplayOfAnInterruptionIsSilentAfterHerLineIsPaused) {
  const auto dir = scratch("interruption");
  const auto video = dir / "kiosk.mp4", log = dir / "events.jsonl";
  const std::string session = std::string(DUBRAVKA_TEST_DATA) + "/recorded_sessions/interruption";
  const auto replay = run("replay " + session + " --quick --split --out " + video.string() + kVideoOptions + " --log " + log.string());
  ASSERT_EQ(replay.status, 0) << replay.output;
  SF_INFO info{};
  SNDFILE* wav = sf_open((dir / "kiosk.wav").string().c_str(), SFM_READ, &info);
  ASSERT_NE(wav, nullptr) << "no kiosk.wav beside the video: " << replay.output;
  std::vector<short> voice(static_cast<std::size_t>(info.frames));
  sf_read_short(wav, voice.data(), info.frames);
  sf_close(wav);
  const auto messages = read_event_log(log, MessageRegistry::with_core_types());
  ASSERT_FALSE(messages.empty());
  const TimePoint t0 = load_session(session).start;  // the render's track begins at the session's start
  // Seconds of her voice (|sample| > 300 in 10 ms windows) between two session times.
  auto loud = [&](double from, double to) {
    const std::size_t window = static_cast<std::size_t>(info.samplerate / 100);
    double seconds = 0;
    for (auto i = static_cast<std::size_t>(std::max(0.0, from) * info.samplerate); i + window <= voice.size() && i < to * info.samplerate; i += window) {
      int peak = 0;
      for (std::size_t k = i; k < i + window; ++k) peak = std::max(peak, std::abs(int(voice[k])));
      seconds += peak > 300 ? 0.01 : 0.0;
    }
    return seconds;
  };
  int pauses = 0;
  double listening = -1;  // when her line was paused (a listen block began while she spoke), -1: not paused
  for (const auto& m : messages) {
    const auto* f = m.get<RealizerFeedback>();
    if (!f || f->kind != "syncPointProgress") continue;
    const double t = to_seconds(m.origin - t0);
    auto ends_with = [&](const std::string& tail) { return f->id.size() > tail.size() && f->id.compare(f->id.size() - tail.size(), tail.size(), tail) == 0; };
    if (ends_with(":listen:start") && loud(t - 0.5, t) > 0.2) listening = t;  // she was speaking: paused now
    if (ends_with(":speech1:start") && listening >= 0 && t - listening > 0.6) {
      ++pauses;
      EXPECT_EQ(loud(listening + 0.3, t - 0.02), 0.0) << "her voice plays on in the pause " << listening << "-" << t << " s";
      listening = -1;
    }
  }
  EXPECT_GE(pauses, 1) << "no pause of her line found in " << log;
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
