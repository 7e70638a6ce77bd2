// `dubravka run --split` live: a video file and two WAV files stand in for the camera and microphones
// (this machine has none); inputs, dialogue, realizer and render run as processes on a private broker.
// The visitor who walks in is seen, greeted by name of her area, and the render writes her with voice.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <set>
#include <string>

#include "cli_support.hpp"
#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "dubravka/mqtt/split_messages.hpp"

namespace dubravka {
namespace {

using test::run;
using test::run_command;

const std::filesystem::path kSession = std::filesystem::path(DUBRAVKA_TEST_DATA) / "recorded_sessions/welcome_second_visitor";

TEST(MqttRender, RunSplitLiveWithDevicesAsComponentsSeesTheVisitorGreetsHerAndDrawsHerWithHerVoice) {
  const auto dir = std::filesystem::temp_directory_path() / ("dubravka-live-split-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto video = dir / "kiosk.mp4";
  const auto log = dir / "events.jsonl";
  const auto r = run("run --split --headless --no-audio --seconds 14 --camera device:" + (kSession / "camera_front.mp4").string() +
                     " --mic left=file:" + (kSession / "mic_left.wav").string() + " --mic right=file:" +
                     (kSession / "mic_right.wav").string() + " --size 320x180 --fps 12 --out " + video.string() + " --log " + log.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("inputs, dialogue, realizer and render as processes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("to left: Hello and welcome to Dubrovnik"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("restarts: inputs 0, dialogue 0, realizer 0, render 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("with her voice"), std::string::npos) << r.output;

  const MessageRegistry registry = mqtt::split_registry();  // the reader keeps a reference
  EventLogReader reader(log, registry);
  bool arrival = false, greeted = false, spoke = false;
  std::set<std::string> ended;
  while (const std::optional<Message> next = reader.next()) {
    const Message& m = *next;
    EXPECT_NE(m.type, VideoFrame::kType);  // frames stay beside the camera
    if (const auto* u = m.get<Users>(); u && u->event == "arrival" && u->area == "left") arrival = true;
    if (const auto* u = m.get<Utterance>(); u && u->addressee == "left" && u->text.rfind("Hello and welcome", 0) == 0) greeted = true;
    if (const auto* f = m.get<RealizerFeedback>(); f && f->kind == "blockProgress") spoke = true;
    if (const auto* c = m.get<mqtt::SplitControl>(); c && c->what == "end") ended.insert(c->from);
  }
  EXPECT_TRUE(arrival) << "the visitor who walks in at 3 s was never seen";
  EXPECT_TRUE(greeted);
  EXPECT_TRUE(spoke) << "the realizer never reported speaking";
  EXPECT_EQ(ended, (std::set<std::string>{"inputs", "dialogue", "realizer", "render"}));
  // The video: about the run's length, with a sound track.
  const auto streams = run_command("ffprobe -v error -show_entries stream=codec_type -of csv=p=0 " + video.string());
  EXPECT_NE(streams.output.find("video"), std::string::npos) << streams.output;
  EXPECT_NE(streams.output.find("audio"), std::string::npos) << streams.output;
  const auto duration = run_command("ffprobe -v error -show_entries format=duration -of csv=p=0 " + video.string());
  EXPECT_GT(std::stod(duration.output), 10.0) << duration.output;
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
