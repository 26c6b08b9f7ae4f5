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
#include <set>
#include <thread>

#include "core/atomic_file.hpp"

namespace ll::test {

namespace fs = std::filesystem;

namespace {

pid_t spawn(const std::vector<std::string>& argv) {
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
  return pid;
}

// Waits for pid, polling killNow() every millisecond: SIGKILLs it when that says so. Polling
// (not sleeping the whole delay) reaps a run that ends early at once. Returns the wait status.
int waitOrKill(pid_t pid, const std::function<bool()>& killNow) {
  int status = 0;
  for (;;) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return status;
    if (killNow()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return status;
}

// ".layerlens-tmp-<pid>-<random>-<name>" -> "<name>" (what the temporary becomes).
std::string targetOf(const fs::path& temporary) {
  const std::string n = temporary.filename().string();
  std::size_t i = kTemporaryPrefix.size();
  while (i < n.size() && ((n[i] >= '0' && n[i] <= '9') || n[i] == '-')) ++i;
  return n.substr(i);
}

bool killedBySignal(int status) { return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL; }

void finalRerun(const std::vector<std::string>& argv, const fs::path& outDir,
                const std::function<void(const fs::path&)>& check) {
  const int final = runAndMaybeKill(argv, -1);
  EXPECT_TRUE(WIFEXITED(final) && WEXITSTATUS(final) == 0) << "the rerun after the kills failed, status " << final;
  EXPECT_EQ(countTemporaries(outDir), 0) << "the rerun left (or did not clean) temporaries in " << outDir;
  check(outDir);
}

}  // namespace

int runAndMaybeKill(const std::vector<std::string>& argv, double delaySeconds) {
  const pid_t pid = spawn(argv);
  if (pid < 0) return -1;
  int status = 0;
  if (delaySeconds < 0) {
    ::waitpid(pid, &status, 0);
    return status;
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(delaySeconds);
  return waitOrKill(pid, [&] { return std::chrono::steady_clock::now() >= until; });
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
    if (killedBySignal(s)) ++rep.killed;
    else EXPECT_TRUE(WIFEXITED(s) && WEXITSTATUS(s) == 0) << "kill " << i << " at " << at << " s: status " << s;
    rep.temporariesSeen += countTemporaries(outDir);
    SCOPED_TRACE("after the kill at " + std::to_string(at) + " s (seed " + std::to_string(rep.seed) + ")");
    check(outDir);
  }
  finalRerun(argv, outDir, check);
  std::cout << "kill loop: full run " << rep.fullSeconds << " s, " << rep.killed << " of " << kills
            << " runs killed, " << rep.temporariesSeen << " temporaries seen after kills\n";
  return rep;
}

KillReport killAtWrites(const std::vector<std::string>& argv, const fs::path& outDir, int kills,
                        const std::function<void(const fs::path&)>& check, const std::string& suffix) {
  auto aimed = [&](const std::string& t) {
    return t.size() >= suffix.size() && t.compare(t.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  KillReport rep;
  std::set<std::string> hit;
  for (int i = 0; i < kills; ++i) {
    std::string target;
    const pid_t pid = spawn(argv);
    EXPECT_GT(pid, 0) << "fork failed";
    if (pid <= 0) break;
    const int s = waitOrKill(pid, [&] {
      std::error_code ec;
      for (fs::recursive_directory_iterator it(outDir, ec), end; !ec && it != end; it.increment(ec))
        if (isTemporary(it->path()) && aimed(targetOf(it->path())) && !hit.count(targetOf(it->path()))) {
          target = targetOf(it->path());
          return true;
        }
      return false;
    });
    if (!killedBySignal(s)) {
      // It finished before a write not hit yet was seen (the small ones are over within a poll).
      EXPECT_TRUE(WIFEXITED(s) && WEXITSTATUS(s) == 0) << "run " << i << ": status " << s;
      check(outDir);
      break;
    }
    ++rep.killed;
    hit.insert(target);
    rep.temporariesSeen += countTemporaries(outDir);
    SCOPED_TRACE("after the kill while writing " + target);
    check(outDir);
  }
  finalRerun(argv, outDir, check);
  std::cout << "kill at writes: " << rep.killed << " runs killed while a temporary was in " << outDir << " (";
  for (const auto& t : hit) std::cout << " " << t;
  std::cout << " ), " << rep.temporariesSeen << " temporaries left by them\n";
  return rep;
}

}  // namespace ll::test
