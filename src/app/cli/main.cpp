// layerlens: the command-line front end. Exit codes (app/cli/exit_codes.hpp, docs/cli.md): 0 done,
// 1 internal error, 2 bad input or usage, 3 ran but a target was not met (`eval`).
#include <cstdio>
#include <exception>
#include <map>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "core/error.hpp"
#include "core/progress_terminal.hpp"
#include "core/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"LayerLens: inspect the tissue layers of head CT and brain MRI", "layerlens"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("layerlens ") + ll::kVersion);
  ll::cli::Context ctx;
  ctx.argv0 = argc > 0 ? argv[0] : "layerlens";
  app.add_option("--threads", ctx.threads, "Worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  app.add_flag("-q,--quiet", ctx.quiet, "No progress or messages on stderr (warnings and errors only)");
  std::map<std::string, ll::ProgressMode> progressModes;
  for (const auto& m : ll::kProgressModeNames) progressModes.emplace(m.name, m.mode);
  app.add_option("--progress", ctx.progressMode,
                 "Progress on stderr: auto (a bar on a terminal, else plain lines), bar, plain, json (one object a "
                 "line, for tools) or none")
      ->transform(CLI::CheckedTransformer(progressModes))
      ->default_str("auto");
  ctx.makeProgress = [&ctx](std::string prefix) {
    return ll::makeStderrProgress(ll::resolveProgressStyle(ctx.progressMode, ctx.quiet), std::move(prefix), ctx.quiet);
  };

  ll::cli::addInfoCommand(app, ctx);
  ll::cli::addConvertCommand(app, ctx);
  ll::cli::addTfCommand(app, ctx);
  ll::cli::addRenderCommand(app, ctx);
  ll::cli::addBenchCommand(app, ctx);
  ll::cli::addFiguresCommand(app, ctx);
  ll::cli::addMriCommand(app, ctx);
  ll::cli::addBidsCommand(app, ctx);
  ll::cli::addEvalCommand(app, ctx);
  ll::cli::addGestureCommand(app, ctx);
  ll::cli::addViewCommand(app, ctx);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return ll::cli::kExitBadInput;
  }
  if (!ctx.run) return ll::cli::kExitOk;
  const auto commands = app.get_subcommands();
  ctx.progress = ctx.makeProgress("layerlens" + (commands.empty() ? std::string() : " " + commands[0]->get_name()));
  // The bar ends (and JSON says "aborted") before the error line.
  auto aborted = [&ctx] { ctx.progress->finish(false); };
  try {
    const int code = ctx.run();
    ctx.progress->finish(true);
    return code;
  } catch (const ll::Error& e) {
    aborted();
    std::fprintf(stderr, "layerlens: error: %s\n", e.what());
    return e.kind() == ll::ErrorKind::Internal ? ll::cli::kExitInternal : ll::cli::kExitBadInput;
  } catch (const CLI::ParseError& e) {
    aborted();
    app.exit(e);
    return ll::cli::kExitBadInput;
  } catch (const std::exception& e) {
    aborted();
    std::fprintf(stderr, "layerlens: error: %s\n", e.what());
    return ll::cli::kExitInternal;
  }
}
