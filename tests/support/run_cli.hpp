#pragma once
// Runs the layerlens executable and captures exit code and output (for CLI tests).
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include "support/test_data.hpp"

namespace ll::test {

struct CliResult {
  int code = -1;
  std::string out;  // stdout and stderr together
};

// Runs a shell command line; `out` is what it writes to stdout (add "2>&1" for stderr too).
inline CliResult runShell(const std::string& cmd) {
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), int(buf.size()), p)) r.out += buf.data();
  int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

inline CliResult runCli(const std::string& args) { return runShell(layerlensExe().string() + " " + args + " 2>&1"); }

}  // namespace ll::test
