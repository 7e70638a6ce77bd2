// `dubravka monitor`: two kiosks on one broker, each kiosk's health and current users from the retained
// messages, kept apart, redrawn as they change.
#include <gtest/gtest.h>

#include <future>
#include <thread>

#include "broker.hpp"
#include "cli_support.hpp"
#include "dubravka/core/health_messages.hpp"
#include "dubravka/core/perception_messages.hpp"

namespace dubravka {
namespace {

using testing::Broker;

Users users(int count, bool left_present) {
  Users u;
  u.count = count;
  u.users = {{"left", left_present, left_present ? "agent" : "", -1, false}, {"right", count > 1, "", -1, !left_present}};
  return u;
}

TEST(MqttMonitorCli, TwoKiosksOnOneBrokerEachWithItsHealthAndUsers) {
  Broker broker;
  SystemClock clock;
  {
    mqtt::MqttBus stradun(broker.client("stradun-1"));
    mqtt::MqttBus pile(broker.client("pile-2"));
    Health h;
    h.interval_s = 5;
    h.cameras = {{"front", 25, "running"}};
    h.microphones = {{"left", -31.5, 0, "running"}};
    h.recognizer = "idle";
    h.rss_mb = 280;
    h.faults = {"speech: bml3 could not be spoken"};
    stradun.publish(make_message(users(1, true), "users", clock.now(), clock));
    stradun.publish(make_message(h, "health", clock.now(), clock));
    pile.publish(make_message(users(2, true), "users", clock.now(), clock));
    stradun.shutdown();  // sent: the broker keeps them (retained)
    pile.shutdown();
  }
  const std::string all = "mqtt://127.0.0.1:" + std::to_string(broker.port());
  const auto r = test::run("monitor --bus " + all + " --once");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 kiosk(s)"), std::string::npos) << r.output;
  const auto s = r.output.find("kiosk stradun-1"), p = r.output.find("kiosk pile-2");
  ASSERT_NE(s, std::string::npos) << r.output;
  ASSERT_NE(p, std::string::npos) << r.output;
  const std::string pile_block = r.output.substr(p, s > p ? s - p : std::string::npos);
  const std::string stradun_block = r.output.substr(s, p > s ? p - s : std::string::npos);
  EXPECT_NE(stradun_block.find("users:  1 (left: present, attention agent; right: empty)"), std::string::npos) << r.output;
  EXPECT_NE(stradun_block.find("camera front 25.0 fps running; mic left -31.5 dBFS running"), std::string::npos) << r.output;
  EXPECT_NE(stradun_block.find("faults: speech: bml3 could not be spoken"), std::string::npos) << r.output;
  EXPECT_NE(pile_block.find("users:  2 (left: present, attention agent; right: present)"), std::string::npos) << r.output;
  EXPECT_NE(pile_block.find("health: unknown (no kiosk.health yet)"), std::string::npos) << r.output;

  // One kiosk by name: the other is not shown.
  const auto one = test::run("monitor --bus " + all + "/pile-2 --once");
  ASSERT_EQ(one.status, 0) << one.output;
  EXPECT_NE(one.output.find("kiosk pile-2"), std::string::npos) << one.output;
  EXPECT_EQ(one.output.find("stradun-1"), std::string::npos) << one.output;

  // Refreshing: the visitor at the Pile gate leaves while the monitor runs.
  auto watching = std::async(std::launch::async, [&] { return test::run("monitor --bus " + all + " --interval 0.3 --seconds 4"); });
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  {
    mqtt::MqttBus pile(broker.client("pile-2"));
    pile.publish(make_message(users(0, false), "users", clock.now(), clock));
    pile.shutdown();
  }
  const auto later = watching.get();
  ASSERT_EQ(later.status, 0) << later.output;
  EXPECT_NE(later.output.find("users:  2 ("), std::string::npos) << later.output;
  const auto last = later.output.rfind("kiosk pile-2");
  ASSERT_NE(last, std::string::npos) << later.output;
  EXPECT_NE(later.output.find("users:  0 (left: empty; right: someone watching)", last), std::string::npos) << later.output;
}

TEST(MqttMonitorCli, SaysWhyItCannotReachTheBroker) {
  int port = 0;
  {
    Broker broker;
    port = broker.port();
  }
  const auto r = test::run("monitor --bus mqtt://127.0.0.1:" + std::to_string(port) + " --once");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("cannot reach the MQTT broker at 127.0.0.1:" + std::to_string(port)), std::string::npos) << r.output;
}

}  // namespace
}  // namespace dubravka
