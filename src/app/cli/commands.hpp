#pragma once
// Subcommand registration. Each cmd_*.cpp defines one add*Command; main.cpp calls them all.
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

#include "core/progress_reporter.hpp"

namespace ll::cli {

// Shared by every subcommand; filled from global options before the subcommand runs.
struct Context {
  int threads = 0;       // 0 = all cores
  bool quiet = false;    // no progress on stderr, only warnings and errors
  ProgressMode progressMode = ProgressMode::Auto;  // --progress
  std::string argv0;     // path of this executable (to find the viewer next to it)
  // The progress sink factory: a reporter on stderr for the job `prefix` ("layerlens mri") in the
  // style --progress and --quiet chose (core/progress_terminal.hpp). main makes the run's
  // reporter with it before the command runs and finishes it afterwards ("done", or "aborted"
  // when the command throws); a command may give it its weighted stages (progress->setPlan).
  std::function<std::shared_ptr<ProgressReporter>(std::string prefix)> makeProgress;
  std::shared_ptr<ProgressReporter> progress;
  // This run's progress and log sinks (log lines go through the reporter, so they do not break
  // the bar); empty sinks until main made the reporter.
  Sinks sinks() const { return progress ? progress->sinks() : Sinks{}; }
  // The chosen subcommand stores its work here; main runs it inside the error handler.
  std::function<int()> run;
};

void addInfoCommand(CLI::App& app, Context& ctx);
void addConvertCommand(CLI::App& app, Context& ctx);
void addTfCommand(CLI::App& app, Context& ctx);
void addRenderCommand(CLI::App& app, Context& ctx);
void addBenchCommand(CLI::App& app, Context& ctx);
void addFiguresCommand(CLI::App& app, Context& ctx);
void addMriCommand(CLI::App& app, Context& ctx);
void addBidsCommand(CLI::App& app, Context& ctx);
void addEvalCommand(CLI::App& app, Context& ctx);
void addGestureCommand(CLI::App& app, Context& ctx);
void addViewCommand(CLI::App& app, Context& ctx);

}  // namespace ll::cli
