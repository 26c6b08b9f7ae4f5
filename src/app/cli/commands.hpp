#pragma once
// Subcommand registration. Each cmd_*.cpp defines one add*Command; main.cpp calls them all.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace ll::cli {

// Shared by every subcommand; filled from global options before the subcommand runs.
struct Context {
  int threads = 0;       // 0 = all cores
  bool quiet = false;    // no progress on stderr
  std::string argv0;     // path of this executable (to find the viewer next to it)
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
void addEvalCommand(CLI::App& app, Context& ctx);
void addGestureCommand(CLI::App& app, Context& ctx);
void addViewCommand(CLI::App& app, Context& ctx);

}  // namespace ll::cli
