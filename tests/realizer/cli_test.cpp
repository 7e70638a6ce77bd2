// The `bml` command (app/src/command_bml.cpp) through its test harness executable.
#include <array>
#include <cstdio>

#include "realizer_test_support.hpp"

namespace dubravka::realizer::test {
namespace {

struct CliRun {
  int status = -1;
  std::string out;
};

CliRun run(const std::string& args) {
  CliRun r;
  std::string command = std::string(DUBRAVKA_BML_CLI) + " " + args + " 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer{};
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.out.append(buffer.data(), n);
  int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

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
  CliRun r = run("bml realize " + dir + "testspeech1.xml " + dir + "testspeech2.xml@0.5");
  EXPECT_EQ(r.status, 0);
  std::vector<std::string> ls = lines(r.out);
  ASSERT_GE(ls.size(), 8u);
  for (const std::string& l : ls) {
    EXPECT_EQ(l.front(), '<') << l;
    EXPECT_EQ(l.back(), '>') << l;
  }
  EXPECT_NE(r.out.find(R"(id="bml1:start" globalTime="0.000")"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(R"(id="bml2:end")"), std::string::npos) << r.out;
}

TEST(BmlCli, RealizeSendsFilesAtTheirTimes) {
  std::string nod = (shared_bml() / "openbmlparser/bmltest/testnod.xml").string();
  CliRun r = run("bml realize " + nod + "@2.25");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find(R"(id="bml1:start" globalTime="2.250")"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(R"(id="bml1:end" globalTime="2.850")"), std::string::npos) << r.out;
}

TEST(BmlCli, UnreadableFileGivesNonZeroStatusButOthersStillRun) {
  std::string nod = (shared_bml() / "openbmlparser/bmltest/testnod.xml").string();
  CliRun r = run("bml realize /nonexistent/x.xml " + nod);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("bml1:end"), std::string::npos);
}

TEST(BmlCli, MalformedFileIsAWarningNotAFailure) {
  CliRun r = run("bml realize " + (shared_bml() / "openbmlparser/bmltest/testinvalidxml.xml").string());
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find(R"(type="PARSING_FAILURE")"), std::string::npos) << r.out;
}

TEST(BmlCli, PlanPrintsATable) {
  CliRun r = run("bml plan " + (shared_bml() / "openbmlparser/bmltest/testoffsetchain.xml").string());
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("block"), std::string::npos);
  for (const char* row : {"h1", "h2", "h3", "h4"}) EXPECT_NE(r.out.find(row), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("start=10.000"), std::string::npos) << r.out;
  EXPECT_EQ(run("bml plan /nonexistent.xml").status, 1);
}

}  // namespace
}  // namespace dubravka::realizer::test
