#pragma once
// Runs a command line as a user would (the dubravka executable by default), capturing its output and exit
// status. Shared by every suite that tests a command.
#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace dubravka::test {

struct CommandResult {
  int status = -1;
  std::string output;  // standard output, and standard error unless it was discarded
};

enum class Stderr { Merged, Discarded };

inline CommandResult run_command(const std::string& command_line, Stderr stderr_ = Stderr::Merged) {
  CommandResult r;
  const std::string command = command_line + (stderr_ == Stderr::Merged ? " 2>&1" : " 2>/dev/null");
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) r.output.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

// `dubravka ARGS`.
inline CommandResult run(const std::string& args) { return run_command(std::string(DUBRAVKA_DUBRAVKA_EXE) + " " + args); }
// `dubravka ARGS`, its standard output only (for commands whose output is parsed; the log is not).
inline CommandResult run_stdout(const std::string& args) {
  std::string line = DUBRAVKA_DUBRAVKA_EXE;  // appended, not `string + " " + args`: GCC 12 -O2 warns falsely on that
  line += ' ';
  line += args;
  return run_command(line, Stderr::Discarded);
}

}  // namespace dubravka::test
