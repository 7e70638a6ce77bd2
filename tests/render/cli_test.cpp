// `dubravka render`: poses from JSON lines to PNG frames and mp4, the visitor and info subcommands, and
// clear errors for bad input.
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "cli_support.hpp"
#include "dubravka/render/image_compare.hpp"
#include "render_test_support.hpp"

namespace dubravka::render {
namespace {

// `dubravka render ARGS`.
dubravka::test::CommandResult run(const std::string& args) { return dubravka::test::run("render " + args); }

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

std::filesystem::path write_poses(const std::string& name, int count) {
  auto m = test::dubravka();
  auto file = test::out_dir() / name;
  std::filesystem::create_directories(test::out_dir());
  std::ofstream out(file);
  for (int i = 0; i < count; ++i) {
    CharacterPose p = test::neutral_pose(*m);
    p.time = i * 0.04;
    set_morph(p, "h_expressions.AE_AA_h", float(i % 2));
    turn_head(*m, p, float(i) * 5.0f, 0.0f);
    nlohmann::json j = p;
    if (i == 1) {
      // The same pose as a bus message.
      out << nlohmann::json{{"type", "realizer.pose"}, {"payload", j}}.dump() << "\n";
    } else {
      out << j.dump() << "\n";
    }
  }
  return file;
}

TEST(RenderCli, PosesToPngFramesAndMp4) {
  test::pin_software_rendering();
  auto poses = write_poses("cli_poses.jsonl", 3);
  auto dir = test::out_dir() / "cli_frames";
  std::filesystem::remove_all(dir);
  auto r = run(q(test::dubravka_glb()) + " --poses " + q(poses) + " --out " + q(dir) + " --size 160x120 --framing face");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("wrote 3 frames"), std::string::npos) << r.output;
  cv::Mat f0 = cv::imread((dir / "frame_00000.png").string()), f1 = cv::imread((dir / "frame_00001.png").string());
  ASSERT_EQ(f0.size(), cv::Size(160, 120));
  ASSERT_FALSE(f1.empty());
  EXPECT_GT(cv::norm(f0, f1, cv::NORM_L1), 1000.0);  // mouth open and head turned

  auto video = test::out_dir() / "cli.mp4";
  r = run(q(test::dubravka_glb()) + " --poses " + q(poses) + " --out " + q(video) + " --size 160x120 --resample --fps 50");
  ASSERT_EQ(r.status, 0) << r.output;
  cv::VideoCapture cap(video.string());
  int n = 0;
  for (cv::Mat f; cap.read(f);) ++n;
  EXPECT_EQ(n, 5);  // 0.08 s at 50 frames/s, both ends
}

TEST(RenderCli, SingleImageAndInfo) {
  auto png = test::out_dir() / "cli_default.png";
  auto r = run(q(test::dubravka_glb()) + " --out " + q(png) + " --size 120x160 --backdrop none");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(cv::imread(png.string()).empty());
  auto scaled = test::out_dir() / "cli_scaled.png";
  r = run(q(test::dubravka_glb()) + " --out " + q(scaled) + " --size 120x160 --backdrop none --render-scale 0.5");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(cv::imread(scaled.string()).size(), cv::Size(120, 160));
  EXPECT_NE(run(q(test::dubravka_glb()) + " --out " + q(scaled) + " --render-scale 0").status, 0);  // out of range
  // Offscreen the default quality (auto) is full: the same picture as asking for it.
  auto full = test::out_dir() / "cli_full.png", fast = test::out_dir() / "cli_fast.png";
  ASSERT_EQ(run(q(test::dubravka_glb()) + " --out " + q(full) + " --size 120x160 --backdrop none --quality full").status, 0);
  ASSERT_EQ(run(q(test::dubravka_glb()) + " --out " + q(fast) + " --size 120x160 --backdrop none --quality fast").status, 0);
  EXPECT_EQ(mean_abs_diff(cv::imread(png.string()), cv::imread(full.string())), 0.0);
  EXPECT_GT(mean_abs_diff(cv::imread(full.string()), cv::imread(fast.string())), 0.0);
  r = run(q(test::dubravka_glb()) + " --out " + q(fast) + " --quality best");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("best"), std::string::npos) << r.output;
  r = run("info " + q(test::dubravka_glb()));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("LeftEye"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("h_expressions.RsmileOpen_h"), std::string::npos);
}

TEST(RenderCli, VisitorSubcommand) {
  auto png = test::out_dir() / "cli_visitor.png";
  auto r = run("visitor " + q(test::assets() / "characters/visitors/Black_M_1_Casual.glb") + " --yaw 30 --pitch -10 --size 128x96 --out " + q(png));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(cv::imread(png.string()).size(), cv::Size(128, 96));
}

TEST(RenderCli, ClearErrors) {
  auto bad = test::out_dir() / "cli_bad.glb";
  std::filesystem::create_directories(test::out_dir());
  {
    std::ifstream in(test::dubravka_glb(), std::ios::binary);
    std::vector<char> head(5000);
    in.read(head.data(), std::streamsize(head.size()));
    std::ofstream(bad, std::ios::binary).write(head.data(), std::streamsize(head.size()));
  }
  auto r = run(q(bad) + " --out " + q(test::out_dir() / "never.png"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("truncated glb"), std::string::npos) << r.output;

  auto junk = test::out_dir() / "cli_junk.jsonl";
  std::ofstream(junk) << "not json\n{\"joints\": 5}\n";
  r = run(q(test::dubravka_glb()) + " --poses " + q(junk) + " --out " + q(test::out_dir() / "never2.png"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("cli_junk.jsonl:1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no poses"), std::string::npos) << r.output;

  r = run(q(test::dubravka_glb()) + " --size 12 --out x.png");
  EXPECT_EQ(r.status, 2);
  r = run(q(test::dubravka_glb()));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace dubravka::render
