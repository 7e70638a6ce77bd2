// `dubravka run --split` live: a video file and two WAV files stand in for the camera and microphones
// (this machine has none); inputs, dialogue, realizer and render run as processes on a private broker.
// The visitor who walks in is seen and greeted, the render writes her with her voice; the dialogue
// killed after the greeting is restarted and goes on from the state it saved, greeting nobody twice.
#include <gtest/gtest.h>

#include <unistd.h>

#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <future>
#include <thread>
#include <regex>
#include <set>
#include <string>

#include "broker.hpp"
#include "cli_support.hpp"
#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/health_messages.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "dubravka/mqtt/split_messages.hpp"

namespace dubravka {
namespace {

using test::run;
using test::run_command;

const std::filesystem::path kSession = std::filesystem::path(DUBRAVKA_TEST_DATA) / "recorded_sessions/welcome_second_visitor";

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(MqttRender, RunSplitLiveWithDevicesAsComponentsGreetsTheVisitorOnceThoughTheDialogueIsKilledAndDrawsHer) {
  testing::Broker broker;
  const std::string bus = broker.url("live-split");
  const auto dir = std::filesystem::temp_directory_path() / ("dubravka-live-split-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto video = dir / "kiosk.mp4";
  const auto log = dir / "events.jsonl";
  auto running = std::async(std::launch::async, [&] {
    // Bounded: a run that does not end fails here with its output rather than at ctest's limit.
    return run_command("timeout -s INT 240 " + std::string(DUBRAVKA_DUBRAVKA_EXE) + " run --split --bus " + bus + " --headless --no-audio --camera device:" + (kSession / "camera_front.mp4").string() +
                     " --mic left=file:" + (kSession / "mic_left.wav").string() + " --mic right=file:" +
                     (kSession / "mic_right.wav").string() + " --size 320x180 --fps 12 --seconds 27 --out " + video.string() + " --log " + log.string());
  });
  if (!testing::greeting_heard(broker, "live-split")) FAIL() << "the greeting never came: " << running.get().output;
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const pid_t dialogue = testing::component_pid("dialogue", bus);
  ASSERT_GT(dialogue, 0);
  ASSERT_EQ(::kill(dialogue, SIGKILL), 0);
  const auto r = running.get();
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("dubravka component dialogue: resuming from the dialogue state saved in this run"), std::string::npos) << r.output;
  EXPECT_EQ(count_of(r.output, "Hello and welcome to Dubrovnik"), 1u) << r.output;
  // The conversation goes on where it was: her question's answer ("yes", about 15 s after it) is taken
  // up, which a dialogue started afresh (no visitor, no question asked) would not do.
  EXPECT_NE(r.output.find("to left: Then you are in for a treat"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("inputs, dialogue, realizer and render as processes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("to left: Hello and welcome to Dubrovnik"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("restarts: inputs 0, dialogue 1, realizer 0, render 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("with her voice"), std::string::npos) << r.output;

  const MessageRegistry registry = mqtt::split_registry();  // the reader keeps a reference
  EventLogReader reader(log, registry);
  bool arrival = false, spoke = false;
  int greeted = 0;
  std::set<std::string> ended;
  while (const std::optional<Message> next = reader.next()) {
    const Message& m = *next;
    EXPECT_NE(m.type, VideoFrame::kType);  // frames stay beside the camera
    if (const auto* u = m.get<Users>(); u && u->event == "arrival" && u->area == "left") arrival = true;
    if (const auto* u = m.get<Utterance>(); u && u->addressee == "left" && u->text.rfind("Hello and welcome", 0) == 0) ++greeted;
    if (const auto* f = m.get<RealizerFeedback>(); f && f->kind == "blockProgress") spoke = true;
    if (const auto* c = m.get<mqtt::SplitControl>(); c && c->what == "end") ended.insert(c->from);
  }
  EXPECT_TRUE(arrival) << "the visitor who walks in at 3 s was never seen";
  EXPECT_EQ(greeted, 1);
  EXPECT_TRUE(spoke) << "the realizer never reported speaking";
  EXPECT_EQ(ended, (std::set<std::string>{"inputs", "dialogue", "realizer", "render"}));
  // The video: about the run's length, with a sound track.
  const auto streams = run_command("ffprobe -v error -show_entries stream=codec_type -of csv=p=0 " + video.string());
  EXPECT_NE(streams.output.find("video"), std::string::npos) << streams.output;
  EXPECT_NE(streams.output.find("audio"), std::string::npos) << streams.output;
  const auto duration = run_command("ffprobe -v error -show_entries format=duration -of csv=p=0 " + video.string());
  EXPECT_GT(std::stod(duration.output), 15.0) << duration.output;
  // The restarted dialogue ended cleanly: the state it saved is cleared from the broker.
  const auto held = run_command("mosquitto_sub -h 127.0.0.1 -p " + std::to_string(broker.port()) +
                                " -t dubravka/live-split/dialogue.state --retained-only -W 2 -C 1");
  EXPECT_EQ(held.output.find('{'), std::string::npos) << "a retained dialogue.state left behind: " << held.output;
  EXPECT_NE(held.output.find("Timed out"), std::string::npos) << held.output;
  std::filesystem::remove_all(dir);
}

// The live split kiosk is watched and edited as the one-process `run` is: the inputs report the devices'
// health every --health-interval (kiosk.health names the camera and both microphones, running, and the
// rate the render component draws at), and the dialogue takes the script the author saves: a broken one
// is refused (kiosk.fault "script"), the mended one taken again.
TEST(MqttRender, RunSplitLiveReportsItsDevicesHealthAndTakesTheScriptTheAuthorSaves) {
  testing::Broker broker;
  const std::string bus = broker.url("live-health");
  const auto dir = std::filesystem::temp_directory_path() / ("dubravka-live-health-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto script = dir / "tour.aiml";
  std::filesystem::copy_file(std::filesystem::path(DUBRAVKA_TEST_DATA) / "../scripts/dubrovnik.aiml", script);
  const auto log = dir / "events.jsonl";
  auto running = std::async(std::launch::async, [&] {
    return run_command("timeout -s INT 240 " + std::string(DUBRAVKA_DUBRAVKA_EXE) + " run --split --bus " + bus +
                       " --headless --no-audio --health-interval 2 --script " + script.string() + " --camera device:" + (kSession / "camera_front.mp4").string() +
                       " --mic left=file:" + (kSession / "mic_left.wav").string() + " --mic right=file:" +
                       (kSession / "mic_right.wav").string() + " --size 160x90 --fps 5 --seconds 16 --out " + (dir / "kiosk.mp4").string() +
                       " --log " + log.string());
  });
  if (!testing::greeting_heard(broker, "live-health")) FAIL() << "the greeting never came: " << running.get().output;
  std::string good;
  {
    std::ifstream in(script);
    good.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(script, std::ios::app) << "<category><pattern>UNCLOSED\n";  // the author's slip
  std::this_thread::sleep_for(std::chrono::seconds(3));
  std::ofstream(script, std::ios::trunc) << good << "\n";  // mended (not the same text: it is looked at again)
  const auto r = running.get();
  ASSERT_EQ(r.status, 0) << r.output;
  const MessageRegistry registry = mqtt::split_registry();
  EventLogReader reader(log, registry);
  std::vector<bool> script_faults;
  std::set<std::string> running_devices;
  int reports = 0;
  double render_fps = 0;
  while (const std::optional<Message> next = reader.next()) {
    if (const auto* f = next->get<Fault>(); f && f->stage == "script") script_faults.push_back(f->active);
    if (const auto* h = next->get<Health>()) {
      ++reports;
      render_fps = std::max(render_fps, h->render_fps);
      for (const auto& c : h->cameras)
        if (c.state == "running") running_devices.insert(c.id);
      for (const auto& m : h->microphones)
        if (m.state == "running" || m.state == "silent") running_devices.insert(m.id);
    }
  }
  EXPECT_GE(reports, 5) << "a health report every 2 s over 16 s";
  EXPECT_GT(render_fps, 1.0) << "the render component draws at 5 frames a second";
  EXPECT_EQ(running_devices.size(), 3u) << "the camera and both microphones";
  EXPECT_EQ(script_faults, (std::vector<bool>{true, false})) << r.output;
  std::filesystem::remove_all(dir);
}

TEST(MqttRender, AnInputsComponentWithNothingToReadIsToldWhatItNeeds) {
  const auto r = run("component inputs --bus mqtt://127.0.0.1:1/k");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--session DIR, or live devices (--camera, --mic or --config), is required"), std::string::npos) << r.output;
  const auto bad = run("component inputs --bus mqtt://127.0.0.1:1/k --mic nowhere");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("nowhere"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace dubravka

namespace dubravka {
namespace {

bool have(const std::string& program) { return test::run_command("command -v " + program).status == 0; }

// With a display (here a private X server) the live split kiosk draws her in a window, from the render
// component; a split replay's `--window` takes the same path.
TEST(MqttRender, RunSplitLiveWithADisplayDrawsHerInAWindow) {
  if (!have("xvfb-run")) GTEST_SKIP() << "no xvfb-run";
  const auto r = test::run_command("xvfb-run -a -s '-screen 0 640x480x24' " + std::string(DUBRAVKA_DUBRAVKA_EXE) +
                                   " run --split --no-audio --seconds 6 --size 320x180 --camera device:" +
                                   (kSession / "camera_front.mp4").string() + " --mic left=file:" +
                                   (kSession / "mic_left.wav").string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("component render: window: (\\d+) frames"))) << r.output;
  EXPECT_GT(std::stoi(m[1]), 30) << r.output;
  EXPECT_EQ(r.output.find("Dubravka seen and heard"), std::string::npos) << "a window, not a video: " << r.output;
}

}  // namespace
}  // namespace dubravka
