// layerlens: the command-line front end. Exit codes (app/cli/exit_codes.hpp, docs/cli.md): 0 done,
// 1 internal error, 2 bad input or usage, 3 ran but a target was not met (`eval`).
#include <cstdio>
#include <exception>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "core/error.hpp"
#include "core/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"LayerLens: inspect the tissue layers of head CT and brain MRI", "layerlens"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("layerlens ") + ll::kVersion);
  ll::cli::Context ctx;
  ctx.argv0 = argc > 0 ? argv[0] : "layerlens";
  app.add_option("--threads", ctx.threads, "Worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  app.add_flag("-q,--quiet", ctx.quiet, "No progress messages on stderr");

  ll::cli::addInfoCommand(app, ctx);
  ll::cli::addConvertCommand(app, ctx);
  ll::cli::addTfCommand(app, ctx);
  ll::cli::addRenderCommand(app, ctx);
  ll::cli::addBenchCommand(app, ctx);
  ll::cli::addFiguresCommand(app, ctx);
  ll::cli::addMriCommand(app, ctx);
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
  try {
    return ctx.run();
  } catch (const ll::Error& e) {
    std::fprintf(stderr, "layerlens: error: %s\n", e.what());
    return e.kind() == ll::ErrorKind::Internal ? ll::cli::kExitInternal : ll::cli::kExitBadInput;
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return ll::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "layerlens: error: %s\n", e.what());
    return ll::cli::kExitInternal;
  }
}
