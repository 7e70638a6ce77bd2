// The session timeline page: what it holds (every row, hover texts, verdicts, nothing fetched), and
// `dubravka timeline` drawing it from an event log.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <unistd.h>

#include "cli_support.hpp"
#include "demo_session.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/kiosk/timeline.hpp"

namespace dubravka::kiosk {
namespace {

using test::demo_page;

TEST(Timeline, ThePageHasARowForEveryPartAndHoverTextsForEveryBar) {
  const std::string html = demo_page();
  for (const char* lane : {"left · presence", "left · voice", "left · words", "right · presence", "right · voice", "right · words",
                           "dialogue · state", "agent · says", "agent · gaze (BML)", "agent · gaze (pose)", "agent · walking (pose)",
                           "agent · gestures", "agent · face", "agent · locomotion", "seen · arrival left", "done · utterance left welcome",
                           "done · utterance left"})
    EXPECT_NE(html.find("data-lane=\"" + std::string(lane) + "\""), std::string::npos) << lane;
  // Details on hover: the whole line (its bar shows what fits), the words heard, the verdicts.
  EXPECT_NE(html.find("<title>to left, 1.50–4.50 s (state FirstTime, block bml1): Hello and welcome to Dubrovnik! I am Dubravka, and I "
                      "will be your guide through the old town.</title>"),
            std::string::npos);
  EXPECT_NE(html.find("<title>recognized 'how old are the walls', 5.00–6.00 s</title>"), std::string::npos);
  EXPECT_NE(html.find("<title>left present, attention agent, 1.00–14.00 s</title>"), std::string::npos);
  EXPECT_NE(html.find("<title>right present, attention other, 3.00–14.00 s</title>"), std::string::npos);
  EXPECT_NE(html.find("<title>gaze on right, 6.40–9.00 s</title>"), std::string::npos);
  EXPECT_NE(html.find("<title>locomotion approach (walk → left, target user.left), block bml1, 1.50–3.50 s</title>"), std::string::npos);
  EXPECT_NE(html.find("class=\"span met\"><title>utterance left welcome, 1.00–2.00 s: met</title>"), std::string::npos);
  EXPECT_NE(html.find("class=\"span unmet\"><title>utterance left, 6.00–8.00 s: not met: such lines at 1.5 s"), std::string::npos);
  EXPECT_NE(html.find("2 of 3 expectations met"), std::string::npos);
  // Self-contained: nothing is fetched (the only address is the SVG namespace).
  for (const char* fetch : {"src=", "href=", "url(", "@import", "<link", "<iframe"}) EXPECT_EQ(html.find(fetch), std::string::npos) << fetch;
  EXPECT_EQ(std::regex_replace(html, std::regex("xmlns=\"http://www.w3.org/2000/svg\""), "").find("http"), std::string::npos);
}

TEST(Timeline, TextFromTheSessionIsEscaped) {
  LocalBus bus;
  TimelineRecorder timeline(bus, test::kStart);
  test::MessageStream stream(bus);
  stream.line(1.0, "left", "Is <b>this</b> \"your\" first time & last?", "bml1");
  const std::string html = timeline.html({"a <session>", 4.0, {}});
  EXPECT_EQ(html.find("<b>this"), std::string::npos);
  EXPECT_NE(html.find("Is &lt;b&gt;this&lt;/b&gt; &quot;your&quot; first time &amp; last?"), std::string::npos);
  EXPECT_NE(html.find("<h1>a &lt;session&gt;</h1>"), std::string::npos);
}

class TimelineCommand : public ::testing::Test {
 protected:
  TimelineCommand() : dir_(std::filesystem::temp_directory_path() / ("dubravka_timeline_cmd_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
  }
  ~TimelineCommand() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(TimelineCommand, DrawsAnEventLogWithTheVerdictsOfAnExpectedFile) {
  {
    LocalBus bus;
    EventLogWriter log(dir_ / "events.jsonl");
    log.attach(bus);
    test::MessageStream stream(bus);
    test::demo_session(stream);
    bus.shutdown();
    log.close();
  }
  std::ofstream(dir_ / "expected.json") << R"({"version": 1,
  "situations": [{"what": "arrival", "area": "left", "from_s": 0.5, "to_s": 1.5}],
  "actions": [
    {"what": "gaze", "target": "right", "min_share": 0.9, "from_s": 6.5, "to_s": 8.5},
    {"what": "wave", "from_s": 1.0, "to_s": 2.0}
  ]})";
  const auto out = dir_ / "page.html";
  const test::CommandResult r = test::run("timeline " + (dir_ / "events.jsonl").string() + " --expected " + (dir_ / "expected.json").string() +
                                          " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 of 3 expectations met"), std::string::npos) << r.output;
  std::ifstream in(out);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("data-lane=\"agent · gaze (pose)\""), std::string::npos);
  EXPECT_NE(html.find("not met: unknown action 'wave' (" + (dir_ / "expected.json").string() + " line 5;"), std::string::npos);
  // A log that is not one: named, refused.
  std::ofstream(dir_ / "bad.jsonl") << "not a log\n";
  const test::CommandResult bad = test::run("timeline " + (dir_ / "bad.jsonl").string() + " --out " + out.string());
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("bad.jsonl"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace dubravka::kiosk
