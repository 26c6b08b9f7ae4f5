// Placeholder for `layerlens gesture`; replaced by the module that owns it.
#include "app/cli/commands.hpp"

namespace ll::cli {

void addGestureCommand(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("gesture", "(not implemented yet)");
  sub->callback([&ctx] { ctx.run = [] { std::fprintf(stderr, "layerlens: gesture is not implemented yet\n"); return 1; }; });
}

}  // namespace ll::cli
