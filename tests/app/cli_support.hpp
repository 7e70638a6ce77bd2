#pragma once
// Runs the dubravka executable as a user would, capturing its output and exit status.
#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace dubravka::test {

struct CommandResult {
  int status = -1;
  std::string output;  // standard output and standard error
};

inline CommandResult run(const std::string& args) {
  CommandResult r;
  const std::string command = std::string(DUBRAVKA_DUBRAVKA_EXE) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) r.output.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

}  // namespace dubravka::test
