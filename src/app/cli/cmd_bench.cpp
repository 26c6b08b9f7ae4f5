// Placeholder for `layerlens bench`; replaced by the module that owns it.
#include "app/cli/commands.hpp"

namespace ll::cli {

void addBenchCommand(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("bench", "(not implemented yet)");
  sub->callback([&ctx] { ctx.run = [] { std::fprintf(stderr, "layerlens: bench is not implemented yet\n"); return 1; }; });
}

}  // namespace ll::cli
