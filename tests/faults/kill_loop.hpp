#pragma once
// The kill loop of test_kill.cpp: run a command to completion once to time it, then start it
// again `kills` times and SIGKILL it at a random moment of each of `kills` equal slots of that
// time, checking the output folder after every kill; then a rerun must complete.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace ll::test {

struct KillReport {
  double fullSeconds = 0;  // one uninterrupted run
  int killed = 0;          // runs that died of the SIGKILL (the others had finished before it)
  int temporariesSeen = 0; // temporaries found after kills (allowed: they are named, and cleaned)
  unsigned seed = 0;
};

// Runs argv (argv[0] is the program) with stdout/stderr to /dev/null; returns the wait status.
// delaySeconds >= 0: SIGKILL after that long (if still running).
int runAndMaybeKill(const std::vector<std::string>& argv, double delaySeconds);

// The non-temporary files under `dir`, recursively, sorted.
std::vector<std::filesystem::path> outputFiles(const std::filesystem::path& dir);
// Temporaries (ll::isTemporary) under `dir`, recursively.
int countTemporaries(const std::filesystem::path& dir);

// check(dir) is called after every kill and after the final rerun; it fails the test (gtest
// ADD_FAILURE) for any output present but incomplete. The seed comes from LAYERLENS_KILL_SEED
// when set (to replay a failure), else from std::random_device; it is printed.
// setup(outDir), when given, runs after outDir is emptied (before the first run and before the
// kills): the inputs a command expects in its output folder (`bids ... group` reads the
// participant level's derivatives there).
KillReport killLoop(const std::vector<std::string>& argv, const std::filesystem::path& outDir, int kills,
                    const std::function<void(const std::filesystem::path&)>& check,
                    const std::function<void(const std::filesystem::path&)>& setup = {});

// Kills aimed at writes, which a command's pipeline leaves little time for: `kills` runs over
// what is in outDir, each SIGKILLed as soon as a temporary of an output not hit before appears
// (polled every millisecond; only outputs whose name ends with `suffix`), check(outDir) after
// each; stops early when a run completes first. Then a rerun must complete, as in killLoop.
// killed: the runs killed while writing.
KillReport killAtWrites(const std::vector<std::string>& argv, const std::filesystem::path& outDir, int kills,
                        const std::function<void(const std::filesystem::path&)>& check,
                        const std::string& suffix = "");

}  // namespace ll::test
