// The timeline page in a real browser: headless Chromium loads it with no script errors (the page's
// script marks the document when it ran; an error handler records any error there), every label fits
// its bar, and a screenshot shows each row's bars in their colours where the time axis puts them.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include "cli_support.hpp"
#include "demo_session.hpp"
#include "dubravka/kiosk/timeline.hpp"

namespace dubravka::kiosk {
namespace {

std::string chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

class TimelineBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    browser_ = chromium();
    if (browser_.empty()) GTEST_SKIP() << "chromium is not installed (Debian package chromium): the browser test of the timeline is skipped";
    char tmpl[] = "/tmp/dubravka_timeline_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }
  // Headless Chromium (as root it needs --no-sandbox) with a profile of its own.
  test::CommandResult browse(const std::string& args, const std::filesystem::path& page) {
    return test::run_command(browser_ + " --headless --no-sandbox --disable-gpu --hide-scrollbars --force-device-scale-factor=1 " +
                                 "--user-data-dir=" + (dir_ / "profile").string() + " " + args + " file://" + page.string(),
                             test::Stderr::Discarded);
  }
  std::filesystem::path write(const std::string& name, const std::string& html) {
    std::ofstream(dir_ / name) << html;
    return dir_ / name;
  }

  std::string browser_;
  std::filesystem::path dir_;
};

using test::demo_page;

// The value of attribute `name` on the element whose text starts at `from` (the first one after it).
std::string attribute(const std::string& text, const std::string& name, std::size_t from = 0) {
  std::smatch m;
  const std::string rest = text.substr(from);
  if (!std::regex_search(rest, m, std::regex(" " + name + "=\"([^\"]*)\""))) return "";
  return m[1];
}

cv::Vec3b colour(const std::string& hex) {  // "#rrggbb" -> BGR
  const long v = std::strtol(hex.c_str() + 1, nullptr, 16);
  return {static_cast<uchar>(v & 0xff), static_cast<uchar>((v >> 8) & 0xff), static_cast<uchar>((v >> 16) & 0xff)};
}

TEST_F(TimelineBrowser, LoadsWithoutScriptErrorsAndTheScreenshotShowsEachRow) {
  const std::string html = demo_page();
  const auto page = write("timeline.html", html);
  // One window size for both runs, so the DOM's measures hold for the screenshot.
  const auto svg_at = html.find("<svg");
  const double x0 = std::stod(attribute(html, "data-x0", svg_at)), pps = std::stod(attribute(html, "data-pps", svg_at));
  const std::string window = "--window-size=" + std::to_string(static_cast<int>(std::stod(attribute(html, "width", svg_at))) + 40) + "," +
                             std::to_string(static_cast<int>(std::stod(attribute(html, "height", svg_at))) + 160);
  const test::CommandResult dom = browse(window + " --dump-dom", page);
  ASSERT_EQ(dom.status, 0) << dom.output;
  EXPECT_NE(dom.output.find("data-timeline=\"ready\""), std::string::npos) << "the page's script did not run to its end";
  EXPECT_EQ(dom.output.find("data-errors="), std::string::npos) << "script errors: " << attribute(dom.output, "data-errors");
  EXPECT_EQ(attribute(dom.output, "data-overflow"), "0") << "labels wider than their bars";
  EXPECT_GT(std::stoi(attribute(dom.output, "data-labels")), 30);
  const int left = std::stoi(attribute(dom.output, "data-svg-left")), top = std::stoi(attribute(dom.output, "data-svg-top"));
  const auto png = dir_ / "timeline.png";
  const test::CommandResult shot = browse(window + " --screenshot=" + png.string(), page);
  ASSERT_EQ(shot.status, 0) << shot.output;
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << "no screenshot in " << png;

  // Each (row, time) must show that row's colour: a pixel near the top of the bar, clear of its label.
  struct Probe { const char* lane; double t; const char* hex; };
  const Probe probes[] = {
      {"left · presence", 5.0, "#7cc47c"},        // present, attending to the agent
      {"right · presence", 8.0, "#f2c14e"},       // present, looking at the other visitor
      {"right · voice", 5.5, "#9467bd"},
      {"right · words", 5.5, "#d8c7ea"},
      {"agent · says", 3.0, "#1f77b4"},           // to the left visitor
      {"agent · says", 8.0, "#ff7f0e"},           // to the right one
      {"agent · says", 11.0, "#17a2b8"},          // to both
      {"agent · gaze (pose)", 3.0, "#aac9ec"},    // on the left user
      {"agent · gaze (pose)", 8.0, "#ffc48a"},    // on the right user
      {"agent · walking (pose)", 2.5, "#5f5f5f"},
      {"seen · arrival left", 1.0, "#1a9641"},    // met
      {"done · utterance left", 7.0, "#d7191c"},  // not met
      {"agent · says", 15.5, "#ffffff"},          // silence: the lane's background (between ticks)
  };
  for (const Probe& p : probes) {
    const auto lane_at = html.find("data-lane=\"" + std::string(p.lane) + "\"");
    ASSERT_NE(lane_at, std::string::npos) << p.lane;
    const double lane_y = std::stod(attribute(html, "data-y", lane_at));
    const int x = left + static_cast<int>(x0 + p.t * pps), y = top + static_cast<int>(lane_y) + 4;
    ASSERT_LT(x, image.cols);
    ASSERT_LT(y, image.rows);
    const cv::Vec3b got = image.at<cv::Vec3b>(y, x), want = colour(p.hex);
    const int diff = std::abs(got[0] - want[0]) + std::abs(got[1] - want[1]) + std::abs(got[2] - want[2]);
    // Background bands alternate white and light grey; a "#ffffff" probe accepts either.
    const bool background = std::string(p.hex) == "#ffffff" && got[0] == got[1] && got[1] == got[2] && got[0] >= 0xf0;
    EXPECT_TRUE(diff <= 12 || background) << p.lane << " at " << p.t << " s (pixel " << x << "," << y << "): BGR " << int(got[0]) << ","
                                          << int(got[1]) << "," << int(got[2]) << ", expected " << p.hex;
  }
}

TEST_F(TimelineBrowser, AScriptErrorOnThePageIsSeen) {
  // The same page with a broken script: the test above would notice.
  std::string html = demo_page();
  html.insert(html.rfind("</body>"), "<script>no_such_function();</script>");
  const test::CommandResult dom = browse("--dump-dom", write("broken.html", html));
  ASSERT_EQ(dom.status, 0) << dom.output;
  EXPECT_NE(attribute(dom.output, "data-errors").find("no_such_function"), std::string::npos) << dom.output.substr(0, 400);
}

}  // namespace
}  // namespace dubravka::kiosk
