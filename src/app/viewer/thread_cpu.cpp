#include "app/viewer/thread_cpu.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ll::app {

ThreadCpuMs threadCpuByRole() {
  ThreadCpuMs t;
  const std::string self = std::to_string(gettid());
  const double msPerTick = 1000.0 / double(sysconf(_SC_CLK_TCK));
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::ifstream in(e.path() / "stat");
    std::string line;
    if (!std::getline(in, line)) continue;
    // "tid (comm) state ..." with utime and stime the 14th and 15th fields; comm may hold spaces.
    const auto open = line.find('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    const std::string comm = line.substr(open + 1, close - open - 1);
    std::istringstream rest(line.substr(close + 2));
    std::string field;
    unsigned long long utime = 0, stime = 0;
    for (int i = 3; i <= 15 && rest >> field; ++i) {
      if (i == 14) utime = std::stoull(field);
      if (i == 15) stime = std::stoull(field);
    }
    const double ms = double(utime + stime) * msPerTick;
    if (e.path().filename() == self)
      t.gui += ms;
    else if (comm.rfind("llvmpipe", 0) == 0)
      t.gl += ms;
    else
      t.render += ms;
  }
  return t;
}

}  // namespace ll::app
