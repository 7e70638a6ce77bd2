// The dubravka executable as a user runs it.
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <string>

namespace {

using dubravka::test::CommandResult;
using dubravka::test::run;

const std::string kSession = std::string(DUBRAVKA_TEST_DATA) + "/recorded_sessions/synthetic_two_visitors";

}  // namespace

TEST(Cli, HelpListsTheCommands) {
  const CommandResult r = run("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("replay"), std::string::npos);
  EXPECT_NE(r.output.find("session"), std::string::npos);
  EXPECT_EQ(run("replay --help").status, 0);
  EXPECT_NE(run("frobnicate").status, 0);
}

TEST(Cli, ReplayOfTheBundledSession) {
  const CommandResult r = run("replay " + kSession);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("replayed 240 frames and 2400 audio blocks"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" 0 dropped"), std::string::npos) << r.output;
}

TEST(Cli, ReplayOfAMissingSessionSaysWhy) {
  const CommandResult r = run("replay /nonexistent/session");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("/nonexistent/session/session.json: session description not found"), std::string::npos) << r.output;
}

TEST(Cli, SessionCheckAndInfo) {
  CommandResult r = run("session check " + kSession);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(": ok (1 camera(s), 2 microphone(s), 24 s)"), std::string::npos) << r.output;
  r = run("session info " + kSession);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\"frame_count\": 240"), std::string::npos) << r.output;
  EXPECT_EQ(run("session check /nonexistent").status, 1);
}
