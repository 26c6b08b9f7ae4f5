#include "kill_loop.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <random>
#include <thread>

#include "core/atomic_file.hpp"

namespace ll::test {

namespace fs = std::filesystem;

int runAndMaybeKill(const std::vector<std::string>& argv, double delaySeconds) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  if (pid < 0) return -1;
  int status = 0;
  if (delaySeconds >= 0) {
    // Poll, so that a run that ends early is reaped at once instead of after the full delay.
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(delaySeconds);
    while (std::chrono::steady_clock::now() < until) {
      if (::waitpid(pid, &status, WNOHANG) == pid) return status;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ::kill(pid, SIGKILL);
  }
  ::waitpid(pid, &status, 0);
  return status;
}

std::vector<fs::path> outputFiles(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (isTemporary(it->path())) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file()) out.push_back(it->path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

int countTemporaries(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (isTemporary(it->path())) {
      ++n;
      if (it->is_directory()) it.disable_recursion_pending();
    }
  return n;
}

KillReport killLoop(const std::vector<std::string>& argv, const fs::path& outDir, int kills,
                    const std::function<void(const fs::path&)>& check,
                    const std::function<void(const fs::path&)>& setup) {
  KillReport rep;
  const char* env = std::getenv("LAYERLENS_KILL_SEED");
  rep.seed = env && *env ? unsigned(std::strtoul(env, nullptr, 10)) : std::random_device{}();
  std::cout << "kill loop seed " << rep.seed << " (LAYERLENS_KILL_SEED replays it)\n";
  std::mt19937 rng(rep.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);

  auto fresh = [&] {
    fs::remove_all(outDir);
    if (setup) setup(outDir);
  };
  fresh();
  const auto t0 = std::chrono::steady_clock::now();
  const int st = runAndMaybeKill(argv, -1);
  rep.fullSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "the uninterrupted run failed, status " << st;
  check(outDir);
  // The kills land on what earlier kills left: every run is also a rerun over a killed one.
  fresh();
  for (int i = 0; i < kills; ++i) {
    const double at = rep.fullSeconds * (double(i) + u(rng)) / double(kills);
    const int s = runAndMaybeKill(argv, at);
    if (WIFSIGNALED(s) && WTERMSIG(s) == SIGKILL) ++rep.killed;
    else EXPECT_TRUE(WIFEXITED(s) && WEXITSTATUS(s) == 0) << "kill " << i << " at " << at << " s: status " << s;
    rep.temporariesSeen += countTemporaries(outDir);
    SCOPED_TRACE("after the kill at " + std::to_string(at) + " s (seed " + std::to_string(rep.seed) + ")");
    check(outDir);
  }
  const int final = runAndMaybeKill(argv, -1);
  EXPECT_TRUE(WIFEXITED(final) && WEXITSTATUS(final) == 0) << "the rerun after the kills failed, status " << final;
  EXPECT_EQ(countTemporaries(outDir), 0) << "the rerun left (or did not clean) temporaries in " << outDir;
  check(outDir);
  std::cout << "kill loop: full run " << rep.fullSeconds << " s, " << rep.killed << " of " << kills
            << " runs killed, " << rep.temporariesSeen << " temporaries seen after kills\n";
  return rep;
}

}  // namespace ll::test
