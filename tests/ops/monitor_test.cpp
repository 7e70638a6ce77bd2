// Which monitor the kiosk goes fullscreen on (screen.monitor, --monitor N|NAME): the configuration
// checks the field, and the choice over the monitors GLFW lists (names as GLFW gives them, the primary
// first) takes a number, a name or a part of one; a monitor that is not there gives a clear warning and
// the primary one. (No display here: the window itself is tried under Xvfb by the view tests.)
#include <gtest/gtest.h>

#include "cli_support.hpp"
#include "dubravka/kiosk/config.hpp"
#include "dubravka/render/context.hpp"

using namespace dubravka;

namespace {

const std::vector<std::string> kMonitors = {"eDP-1", "HDMI-1", "DP-2"};

std::string config_with_monitor(const std::string& monitor) {
  return R"({"format": "dubravka-kiosk", "version": 1, "cameras": [{"source": "file:cam.mp4"}],
  "screen": {"mode": "fullscreen",
             "monitor": )" + monitor + R"(}})";
}

TEST(Monitor, TheChoiceTakesANumberANameOrAPartOfOne) {
  std::string warning;
  EXPECT_EQ(render::choose_monitor(kMonitors, "", &warning), 0);
  EXPECT_EQ(render::choose_monitor(kMonitors, "primary", &warning), 0);
  EXPECT_EQ(render::choose_monitor(kMonitors, "1", &warning), 0);
  EXPECT_EQ(render::choose_monitor(kMonitors, "3", &warning), 2);
  EXPECT_EQ(render::choose_monitor(kMonitors, "HDMI-1", &warning), 1);
  EXPECT_EQ(render::choose_monitor(kMonitors, "hdmi", &warning), 1);
  EXPECT_EQ(render::choose_monitor(kMonitors, "DP-2", &warning), 2);  // the exact name before a part ("eDP-1" has "DP-")
  EXPECT_TRUE(warning.empty()) << warning;
}

TEST(Monitor, AMissingMonitorGivesAClearWarningAndThePrimaryOne) {
  std::string warning;
  EXPECT_EQ(render::choose_monitor(kMonitors, "VGA-1", &warning), 0);
  EXPECT_EQ(warning, "monitor 'VGA-1' is not connected (there: 1 'eDP-1', 2 'HDMI-1', 3 'DP-2'): using the primary one, 'eDP-1'");
  EXPECT_EQ(render::choose_monitor(kMonitors, "4", &warning), 0);
  EXPECT_NE(warning.find("monitor '4' is not connected"), std::string::npos) << warning;
  EXPECT_EQ(render::choose_monitor({}, "HDMI-1", &warning), -1);
  EXPECT_EQ(warning, "no monitor is connected");
}

TEST(Monitor, TheConfigurationChecksTheField) {
  EXPECT_EQ(kiosk::parse_kiosk_config(config_with_monitor(R"("HDMI-1")"), "/etc/dubravka/kiosk.json").monitor, "HDMI-1");
  EXPECT_EQ(kiosk::parse_kiosk_config(config_with_monitor(R"("2")"), "/etc/dubravka/kiosk.json").monitor, "2");
  for (const std::string bad : {R"("0")", R"("  ")", "2"}) {
    try {
      kiosk::parse_kiosk_config(config_with_monitor(bad), "/etc/dubravka/kiosk.json");
      ADD_FAILURE() << bad << " was taken";
    } catch (const InputError& e) {
      ASSERT_EQ(e.diagnostics().size(), 1u) << bad;
      EXPECT_EQ(e.diagnostics()[0].line, 3) << bad << ": " << e.diagnostics()[0].to_string();
      EXPECT_NE(e.diagnostics()[0].reason.find("monitor"), std::string::npos) << e.diagnostics()[0].to_string();
    }
  }
}

TEST(Monitor, CheckConfigSaysWhichMonitorAndABadOptionIsRefused) {
  const auto ok = test::run("run --check-config --camera file:x.mp4 --fullscreen --monitor HDMI-1");
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("screen: fullscreen on monitor 'HDMI-1'"), std::string::npos) << ok.output;
  const auto bad = test::run("run --check-config --camera file:x.mp4 --fullscreen --monitor 0");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("--monitor '0': must be primary, a number from 1"), std::string::npos) << bad.output;
}

}  // namespace
