// The bundled recorded session replayed with its bus over MQTT: the run decides what the in-process
// run decides, and a second process on the broker, seeing only what crossed it, finds every situation
// and agent action of expected.json. And the command line's errors about the bus.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <regex>
#include <thread>

#include "broker.hpp"
#include "cli_support.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/session.hpp"
#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/kiosk/session_check.hpp"

namespace dubravka {
namespace {

using testing::Broker;

const std::string kSession = std::string(DUBRAVKA_TEST_DATA) + "/recorded_sessions/welcome_second_visitor";

// The lines that say what was decided: the transcript, the agent's state and each expectation's verdict.
std::vector<std::string> decisions(const std::string& output) {
  std::vector<std::string> out;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("  [", 0) == 0 || line.rfind("agent:", 0) == 0 || line.rfind("inputs:", 0) == 0 ||
        line.find("expected.json:") != std::string::npos)
      out.push_back(line);
  return out;
}

TEST(MqttCli, TheCommandLineSaysWhyItCannotUseTheBus) {
  int port = 0;
  {
    Broker broker;
    port = broker.port();
  }
  const std::string& session = kSession;
  const auto away = test::run("replay " + session + " --bus mqtt://127.0.0.1:" + std::to_string(port) + "/k1");
  EXPECT_EQ(away.status, 2) << away.output;
  EXPECT_NE(away.output.find("dubravka replay: --bus: cannot reach the MQTT broker at 127.0.0.1:" + std::to_string(port)),
            std::string::npos) << away.output;
  const auto bad = test::run("run --session " + session + " --headless --bus mqtt://127.0.0.1/two/levels");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("bad bus address 'mqtt://127.0.0.1/two/levels'"), std::string::npos) << bad.output;
}

// An event log that cannot be created is refused up front, as `run --split` refuses it: nothing is replayed.
TEST(MqttCli, ReplaySplitRefusesALogItCannotWriteBeforeReplaying) {
  const auto r = test::run("replay " + kSession + " --split --log /nonexistent-dubravka/events.jsonl");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("dubravka replay --split: /nonexistent-dubravka/events.jsonl"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cannot create event log"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("components"), std::string::npos) << "the components were started: " << r.output;
}

TEST(MqttReplay, TheBundledSessionOverTheBrokerDecidesAsInProcessAndAFarClientSeesItAll) {
  Broker broker;
  const Session session = load_session(kSession);
  ASSERT_TRUE(session.expected);
  mqtt::MqttBus far(broker.client("k1"));
  kiosk::SessionCheck far_check(far, session.start);

  // A third process records what crosses the broker (`dubravka component log`).
  const std::filesystem::path events = broker.dir() / "far-events.jsonl";
  const pid_t logger = ::fork();
  ASSERT_GE(logger, 0);
  if (logger == 0) {
    const std::string url = broker.url("k1");
    ::execl(DUBRAVKA_DUBRAVKA_EXE, "dubravka", "component", "log", "--bus", url.c_str(), "--log", events.c_str(),
            "--idle", "10", "--seconds", "110", static_cast<char*>(nullptr));  // 10 s: an inline decode can pause it seconds under load
    ::_exit(127);
  }
  for (int i = 0; i < 200 && !std::filesystem::exists(events); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(std::filesystem::exists(events)) << "dubravka component log did not start";

  const auto local = test::run("replay " + kSession + " --check --transcript");
  ASSERT_EQ(local.status, 0) << local.output;
  const auto over = test::run("replay " + kSession + " --check --transcript --bus " + broker.url("k1"));
  ASSERT_EQ(over.status, 0) << over.output;
  EXPECT_EQ(decisions(over.output), decisions(local.output));
  EXPECT_GT(decisions(local.output).size(), 10u);

  std::smatch m;
  ASSERT_TRUE(std::regex_search(over.output, m, std::regex(R"(mqtt: (\d+) sent on dubravka/k1/#)"))) << over.output;
  const std::uint64_t sent = std::stoull(m[1]);
  EXPECT_GT(sent, 1000u);
  for (int i = 0; i < 100 && far.mqtt_stats().received < sent; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  far.shutdown();
  const mqtt::MqttStats st = far.mqtt_stats();
  EXPECT_EQ(st.received, sent);
  EXPECT_EQ(st.lost, 0u);
  const auto results = far_check.check(*session.expected);
  ASSERT_FALSE(results.empty());
  std::ostringstream report;
  EXPECT_EQ(kiosk::print_check(results, report), 0) << "seen across the broker:\n" << report.str();

  int status = 0;
  ASSERT_EQ(::waitpid(logger, &status, 0), logger);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  const MessageRegistry registry = MessageRegistry::with_core_types();
  EventLogReader reader(events, registry);
  std::uint64_t logged = 0, utterances = 0;
  while (auto message = reader.next()) {
    ++logged;
    utterances += message->get<Utterance>() != nullptr;
  }
  EXPECT_TRUE(reader.problems().empty());
  EXPECT_EQ(logged, sent);
  EXPECT_GE(utterances, 4u);
}

}  // namespace
}  // namespace dubravka
