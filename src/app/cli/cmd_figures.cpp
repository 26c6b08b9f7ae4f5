// Placeholder for `layerlens figures`; replaced by the module that owns it.
#include "app/cli/commands.hpp"

namespace ll::cli {

void addFiguresCommand(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("figures", "(not implemented yet)");
  sub->callback([&ctx] { ctx.run = [] { std::fprintf(stderr, "layerlens: figures is not implemented yet\n"); return 1; }; });
}

}  // namespace ll::cli
