// `dubravka check` and `dubravka chat --events`, run through CLI11 as main() will run them.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <sstream>

#include "dubravka/app/commands.hpp"
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

struct CommandRun {
  int exit_code = -1;
  std::string out, err;
};

CommandRun run_command(std::vector<std::string> args) {
  CLI::App root{"test"};
  root.require_subcommand(1);
  CommandRun run;
  dubravka::app::add_check_command(root, run.exit_code);
  dubravka::app::add_chat_command(root, run.exit_code);
  std::ostringstream out, err;
  auto* old_out = std::cout.rdbuf(out.rdbuf());
  auto* old_err = std::cerr.rdbuf(err.rdbuf());
  std::reverse(args.begin(), args.end());  // CLI11 takes a reversed vector
  try {
    root.parse(args);
  } catch (...) {
    std::cout.rdbuf(old_out);
    std::cerr.rdbuf(old_err);
    throw;
  }
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  run.out = out.str();
  run.err = err.str();
  return run;
}

const std::string kData = std::string(DUBRAVKA_TEST_DATA) + "/data/";
const std::string kScript = std::string(DUBRAVKA_SCRIPTS_DIR) + "/dubrovnik.aiml";

TEST(CheckCommand, CleanScriptPasses) {
  auto run = run_command({"check", kScript});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.out, "");
  EXPECT_NE(run.err.find("0 error(s), 0 warning(s)"), std::string::npos) << run.err;
}

TEST(CheckCommand, ErrorsFailWithTheirPositions) {
  auto run = run_command({"check", kData + "bad/srai_loop.aiml"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.out.find("srai_loop.aiml:4:51: error: srai loop"), std::string::npos) << run.out;
}

TEST(CheckCommand, WarningsFailOnlyWhenStrict) {
  EXPECT_EQ(run_command({"check", kData + "bad/warnings_only.aiml"}).exit_code, 0);
  EXPECT_EQ(run_command({"check", "--strict", kData + "bad/warnings_only.aiml"}).exit_code, 1);
}

TEST(ChatCommand, EventsFilePrintsTheTranscript) {
  auto run = run_command({"chat", kScript, "--events", kData + "02_second_visitor_interrupts.events.jsonl", "--bml"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("[20.000] Tour -> right (interrupt) bml4: Hello, and welcome!"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("    <bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"bml4\""), std::string::npos);
}

TEST(ChatCommand, RefusesAScriptWithErrors) {
  auto run = run_command({"chat", kData + "bad/bad_conditions.aiml", "--events", kData + "01_waiting_and_welcome.events.jsonl"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("bad_conditions.aiml:5:5: error: bad condition"), std::string::npos) << run.err;
  EXPECT_EQ(run.out, "");
}

}  // namespace
}  // namespace dubravka::dialogue::testing
