// Placeholder for `layerlens view`; replaced by the module that owns it.
#include "app/cli/commands.hpp"

namespace ll::cli {

void addViewCommand(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("view", "(not implemented yet)");
  sub->callback([&ctx] { ctx.run = [] { std::fprintf(stderr, "layerlens: view is not implemented yet\n"); return 1; }; });
}

}  // namespace ll::cli
