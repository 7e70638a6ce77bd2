// The `bml` command (app/src/command_bml.cpp) through its test harness executable.
#include <cstdio>

#include "cli_support.hpp"
#include "realizer_test_support.hpp"

namespace dubravka::realizer::test {
namespace {

using dubravka::test::run_stdout;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (from < text.size()) {
    std::size_t nl = text.find('\n', from);
    out.push_back(text.substr(from, nl - from));
    if (nl == std::string::npos) break;
    from = nl + 1;
  }
  return out;
}

TEST(BmlCli, RealizePrintsOneFeedbackElementPerLine) {
  std::string dir = (shared_bml() / "bmlrealizertester/bml-1/asap/appendafter/").string();
  auto r = run_stdout("bml realize " + dir + "testspeech1.xml " + dir + "testspeech2.xml@0.5");
  EXPECT_EQ(r.status, 0);
  std::vector<std::string> ls = lines(r.output);
  ASSERT_GE(ls.size(), 8u);
  for (const std::string& l : ls) {
    EXPECT_EQ(l.front(), '<') << l;
    EXPECT_EQ(l.back(), '>') << l;
  }
  EXPECT_NE(r.output.find(R"(id="bml1:start" globalTime="0.000")"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(R"(id="bml2:end")"), std::string::npos) << r.output;
}

TEST(BmlCli, RealizeSendsFilesAtTheirTimes) {
  std::string nod = (shared_bml() / "openbmlparser/bmltest/testnod.xml").string();
  auto r = run_stdout("bml realize " + nod + "@2.25");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find(R"(id="bml1:start" globalTime="2.250")"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(R"(id="bml1:end" globalTime="2.850")"), std::string::npos) << r.output;
}

TEST(BmlCli, UnreadableFileGivesNonZeroStatusButOthersStillRun) {
  std::string nod = (shared_bml() / "openbmlparser/bmltest/testnod.xml").string();
  auto r = run_stdout("bml realize /nonexistent/x.xml " + nod);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("bml1:end"), std::string::npos);
}

TEST(BmlCli, MalformedFileIsAWarningNotAFailure) {
  auto r = run_stdout("bml realize " + (shared_bml() / "openbmlparser/bmltest/testinvalidxml.xml").string());
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find(R"(type="PARSING_FAILURE")"), std::string::npos) << r.output;
}

TEST(BmlCli, PlanPrintsATable) {
  auto r = run_stdout("bml plan " + (shared_bml() / "openbmlparser/bmltest/testoffsetchain.xml").string());
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("block"), std::string::npos);
  for (const char* row : {"h1", "h2", "h3", "h4"}) EXPECT_NE(r.output.find(row), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("start=10.000"), std::string::npos) << r.output;
  EXPECT_EQ(run_stdout("bml plan /nonexistent.xml").status, 1);
}

}  // namespace
}  // namespace dubravka::realizer::test
