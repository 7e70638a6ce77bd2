// The kiosk's components as separate processes on a real broker (`replay --split`): a recorded session
// replayed through them decides exactly what the one-process replay decides: the same situations and
// agent actions (the expectation checker's verdicts), the same transcript, and the same decision
// messages at the same session times in the event log.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <thread>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "broker.hpp"
#include "cli_support.hpp"
#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/mqtt/split_messages.hpp"

namespace dubravka {
namespace {

using testing::Broker;
using testing::component_pid;
using testing::greeting_heard;

const std::string kSessions = std::string(DUBRAVKA_TEST_DATA) + "/recorded_sessions/";

// The lines that say what was decided: the transcript, the agent's state, the inputs' counts and each
// expectation's verdict.
std::vector<std::string> decisions(const std::string& output) {
  std::vector<std::string> out;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("  [", 0) == 0 || line.rfind("agent:", 0) == 0 || line.rfind("inputs:", 0) == 0 ||
        line.rfind("gaze:", 0) == 0 || line.find("expected.json:") != std::string::npos)
      out.push_back(line);
  return out;
}

// Per message type, what the users, the recognizer, the dialogue and the realizer said, with origins.
std::map<std::string, std::vector<std::string>> decided(const std::filesystem::path& log) {
  static const std::set<std::string> kinds = {"input.users", "input.speech.recognized", "input.speech.unrecognized",
                                              "input.speech.collision", "dialogue.grammar", "dialogue.utterance",
                                              "output.bml", "realizer.feedback"};
  std::map<std::string, std::vector<std::string>> out;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object() || !j.contains("type") || !kinds.count(j["type"].get<std::string>())) continue;
    out[j["type"]].push_back(std::to_string(j["origin_ns"].get<std::int64_t>()) + " " + j["payload"].dump());
  }
  return out;
}

void expect_same_decisions(const std::string& session, const std::string& bus, const std::string& options = "") {
  // With the process id: another checkout's tests may run beside these on the same machine.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("dubravka-split-" + session + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string replay = "replay " + kSessions + session + " --quick --check --transcript " + options;
  const auto one = test::run(replay + " --log " + (dir / "one.jsonl").string());
  ASSERT_EQ(one.status, 0) << one.output;
  const auto split = test::run(replay + " --split --log " + (dir / "split.jsonl").string() + (bus.empty() ? "" : " --bus " + bus));
  ASSERT_EQ(split.status, 0) << split.output;
  EXPECT_NE(split.output.find("split: dialogue, realizer, inputs as processes"), std::string::npos) << split.output;
  EXPECT_NE(split.output.find("restarts: dialogue 0, realizer 0, inputs 0"), std::string::npos) << split.output;
  EXPECT_NE(split.output.find("all expectations met"), std::string::npos) << split.output;
  EXPECT_EQ(decisions(split.output), decisions(one.output));
  EXPECT_GT(decisions(one.output).size(), 10u);
  const auto a = decided(dir / "one.jsonl"), b = decided(dir / "split.jsonl");
  EXPECT_FALSE(a.at("dialogue.utterance").empty());
  EXPECT_FALSE(a.at("output.bml").empty());
  for (const auto& [type, said] : a) EXPECT_EQ(b.count(type) ? b.at(type) : std::vector<std::string>{}, said) << type;
  std::filesystem::remove_all(dir);
}

// With the speech timed by the word-timing network (`--timing predicted`): with `exact` timing a line
// can last up to 81 ms longer in the realizer's own process than in the one-process kiosk, because there
// espeak-ng (one engine per process) also serves the recognizer's pronunciations and its state then changes
// the agent's speech (core/espeak_engine.hpp): in welcome_second_visitor her "As I was saying" then
// starts one step (0.1 s) later split. Split, the realizer's speech no longer depends on the recognizer.
TEST(MqttSplit, TheBundledSessionThroughSeparateProcessesOnABrokerDecidesAsOneProcess) {
  Broker broker;
  expect_same_decisions("welcome_second_visitor", broker.url("split-welcome"), "--timing predicted");
}

TEST(MqttSplit, TwoVisitorsAndAPasserBehind_OnItsOwnPrivateBroker_DecideAsOneProcess) {
  expect_same_decisions("passer_behind", "", "--timing predicted");
}

// Supervision: the realizer killed mid-session is started again (logged, with backoff); it asks for the
// session's start, the dialogue sends it the step it was working on again, and the session goes on to
// its end. (What the dead realizer was saying is lost: verdicts are not compared here.)
TEST(MqttSplit, TheRealizerKilledMidSessionIsRestartedAndTheSessionGoesOnToItsEnd) {
  Broker broker;
  const std::string bus = broker.url("split-kill");
  auto replay = std::async(std::launch::async, [&] {
    return test::run("replay " + kSessions + "welcome_second_visitor --quick --split --bus " + bus);
  });
  // While the realizer speaks the welcome (an 8 s sleep once killed it before the session began at load 14).
  ASSERT_TRUE(greeting_heard(broker, "split-kill")) << "the greeting never came";
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const pid_t realizer = component_pid("realizer", bus);
  ASSERT_GT(realizer, 0);
  ASSERT_EQ(::kill(realizer, SIGKILL), 0);
  const auto r = replay.get();
  EXPECT_NE(r.output.find("split: component realizer killed by signal 9; restarting in 500 ms"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("split: the realizer is back: step "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("dubravka component inputs: 520 frames"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("dubravka component realizer: done"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("restarts: dialogue 0, realizer 1, inputs 0"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace dubravka

namespace dubravka {
namespace {

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The dialogue SIGKILLed mid-session, after the greeting: restarted, it goes on from the state it saved
// on the broker (retained dialogue.state), asks the inputs for the step in progress, and the visitor
// is not greeted twice. A bad retained state left from before (here: not even JSON) is refused with a
// message and the first dialogue starts afresh.
TEST(MqttSplit, TheDialogueKilledAfterTheGreetingResumesFromItsSavedStateAndGreetsNobodyTwice) {
  Broker broker;
  const std::string kiosk = "split-dialogue-kill";
  const std::string bus = broker.url(kiosk);
  const std::string pub = "mosquitto_pub -h 127.0.0.1 -p " + std::to_string(broker.port()) + " -r -q 1 -t dubravka/" +
                          kiosk + "/dialogue.state -m 'not a state'";
  ASSERT_EQ(std::system(pub.c_str()), 0) << pub;
  const std::string replay = "replay " + kSessions + "welcome_second_visitor --quick --check --transcript --timing predicted";
  const auto one = test::run(replay);
  ASSERT_EQ(one.status, 0) << one.output;
  auto split = std::async(std::launch::async, [&] { return test::run(replay + " --split --bus " + bus); });
  // Once the greeting has been said, and a moment more.
  ASSERT_TRUE(greeting_heard(broker, kiosk)) << "the greeting never came";
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const pid_t dialogue = component_pid("dialogue", bus);
  ASSERT_GT(dialogue, 0);
  ASSERT_EQ(::kill(dialogue, SIGKILL), 0);
  const auto r = split.get();
  EXPECT_NE(r.output.find("refused a message on dubravka/" + kiosk + "/dialogue.state"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("split: component dialogue killed by signal 9; restarting in 500 ms"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("dubravka component dialogue: resuming from the dialogue state saved at step "), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("split: the dialogue is back: step "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("restarts: dialogue 1, realizer 0, inputs 0"), std::string::npos) << r.output;
  EXPECT_EQ(count_of(r.output, "Hello and welcome to Dubrovnik"), 1u) << r.output;
  // What was decided after the restart is what one process decides.
  EXPECT_EQ(decisions(r.output), decisions(one.output)) << r.output;
  EXPECT_NE(r.output.find("all expectations met"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace dubravka

namespace dubravka {
namespace {

// The broker stopped and started again mid-session: every client reconnects (with backoff), what was
// lost on the way is counted and logged, a step or an answer lost is asked for again, nothing crashes
// and the replay ends. (What it decides may differ from one process when a decision message was lost.)
TEST(MqttSplit, TheBrokerRestartedMidSessionClientsReconnectLossesAreCountedAndTheReplayEnds) {
  Broker broker;
  const std::string bus = broker.url("split-broker-restart");
  auto split = std::async(std::launch::async, [&] {
    return test::run("replay " + kSessions + "welcome_second_visitor --quick --check --transcript --split --bus " + bus);
  });
  ASSERT_TRUE(greeting_heard(broker, "split-broker-restart")) << "the greeting never came";
  std::this_thread::sleep_for(std::chrono::seconds(1));
  broker.stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  broker.start();
  const auto r = split.get();
  for (const std::string role : {"inputs", "dialogue", "realizer"}) {
    EXPECT_NE(r.output.find("dubravka-split-broker-restart-" + role), std::string::npos) << role << r.output;
    EXPECT_NE(r.output.find("dubravka component " + role + ": mqtt: "), std::string::npos) << role << r.output;
  }
  EXPECT_NE(r.output.find("lost the broker 127.0.0.1:" + std::to_string(broker.port())), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("connected again to 127.0.0.1:" + std::to_string(broker.port())), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2 connection(s)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("dubravka component inputs: 520 frames"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("dubravka component realizer: done"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("restarts: dialogue 0, realizer 0, inputs 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("agent: "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("did not settle"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("the components did not finish"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace dubravka
