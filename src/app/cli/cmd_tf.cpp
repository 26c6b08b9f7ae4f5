// Placeholder for `layerlens tf`; replaced by the module that owns it.
#include "app/cli/commands.hpp"

namespace ll::cli {

void addTfCommand(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("tf", "(not implemented yet)");
  sub->callback([&ctx] { ctx.run = [] { std::fprintf(stderr, "layerlens: tf is not implemented yet\n"); return 1; }; });
}

}  // namespace ll::cli
