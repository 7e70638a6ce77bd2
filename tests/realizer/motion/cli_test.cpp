// `dubravka bml realize FILE --pose-out poses.jsonl --fps 30 --rig PROFILE`.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "cli_support.hpp"
#include "motion_test_support.hpp"

namespace dubravka::realizer::motion::test {
namespace {

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("dubravka_motion_" + std::to_string(::getpid()) + "_" + name);
}

int run(const std::string& args) { return dubravka::test::run(args).status; }

TEST(PoseOut, WritesOneReadablePoseLinePerFrame) {
  for (const char* rig_name : {"dubravka", "robot_expressive"}) {
    std::filesystem::path script = temp("script.xml"), out = temp(std::string(rig_name) + ".jsonl");
    std::ofstream(script) << bml("<head id=\"h1\" lexeme=\"NOD\"/><face id=\"f1\" type=\"facs\" au=\"4\" intensity=\"D\"/>"
                                 "<gesture id=\"g1\" lexeme=\"WAVE\"/>");
    ASSERT_EQ(run("bml realize " + script.string() + " --pose-out " + out.string() + " --fps 30 --rig " + rig_name), 0);
    std::ifstream in(out);
    std::string line;
    int frames = 0;
    double last_t = -1;
    bool moved = false;
    while (std::getline(in, line)) {
      nlohmann::json j = nlohmann::json::parse(line);
      CharacterPose p = j.get<CharacterPose>();
      EXPECT_EQ(p.character, rig_name);
      EXPECT_NEAR(p.time, frames / 30.0, 1e-9);
      EXPECT_GT(p.time, last_t);
      last_t = p.time;
      EXPECT_FALSE(p.joints.empty());
      EXPECT_TRUE(j.contains("standard"));
      for (const ChannelWeight& c : p.channels)
        if (c.channel == "AU4" && c.weight > 0.5f) moved = true;
      ++frames;
    }
    // The block lasts about 2.1 s (the wave); one second of tail.
    EXPECT_GE(frames, 80) << rig_name;
    EXPECT_LE(frames, 110) << rig_name;
    EXPECT_TRUE(moved);
    std::filesystem::remove(out);
    std::filesystem::remove(script);
  }
}

// Speech moves the lips in the pose stream: visemes open and close with the words (a bilabial closes
// the mouth), and the mouth is at rest once the sentence is over.
TEST(PoseOut, SpeechDrivesTheVisemesAndTheJaw) {
  std::filesystem::path script = temp("speech.xml"), out = temp("speech.jsonl");
  std::ofstream(script) << bml("<speech id=\"s1\"><text>Welcome to Dubrovnik, my beautiful city by the sea.</text></speech>");
  ASSERT_EQ(run("bml realize " + script.string() + " --pose-out " + out.string() + " --fps 30 --rig dubravka"), 0);
  std::ifstream in(out);
  std::string line;
  int frames = 0, open_frames = 0, closed_lips = 0;
  double last_open = 0;
  while (std::getline(in, line)) {
    CharacterPose p = nlohmann::json::parse(line).get<CharacterPose>();
    float open = 0, pp = 0;
    for (const ChannelWeight& c : p.channels) {
      if (c.channel == "viseme_aa" || c.channel == "viseme_O" || c.channel == "viseme_E" || c.channel == "viseme_I") open = std::max(open, c.weight);
      if (c.channel == "viseme_PP") pp = c.weight;
    }
    if (open > 0.3f) {
      ++open_frames;
      last_open = p.time;
    }
    if (pp > 0.3f) ++closed_lips;
    ++frames;
  }
  EXPECT_GT(frames, 60);
  EXPECT_GT(open_frames, 10);  // vowels over about three seconds of speech
  EXPECT_GT(closed_lips, 0);   // "my", "beautiful", "by"
  EXPECT_LT(last_open, frames / 30.0 - 0.5);  // the tail after the sentence is silent
  std::filesystem::remove(out);
  std::filesystem::remove(script);
}

TEST(PoseOut, AMissingRigIsAnError) {
  std::filesystem::path script = temp("script2.xml");
  std::ofstream(script) << bml("<head id=\"h1\" lexeme=\"NOD\"/>");
  EXPECT_NE(run("bml realize " + script.string() + " --pose-out " + temp("x.jsonl").string() + " --rig no_such_rig"), 0);
  std::filesystem::remove(script);
}

}  // namespace
}  // namespace dubravka::realizer::motion::test
