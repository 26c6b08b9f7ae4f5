// Placeholder for `layerlens eval`; replaced by the module that owns it.
#include "app/cli/commands.hpp"

namespace ll::cli {

void addEvalCommand(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("eval", "(not implemented yet)");
  sub->callback([&ctx] { ctx.run = [] { std::fprintf(stderr, "layerlens: eval is not implemented yet\n"); return 1; }; });
}

}  // namespace ll::cli
