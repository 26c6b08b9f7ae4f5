// Placeholder for `layerlens render`; replaced by the module that owns it.
#include "app/cli/commands.hpp"

namespace ll::cli {

void addRenderCommand(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("render", "(not implemented yet)");
  sub->callback([&ctx] { ctx.run = [] { std::fprintf(stderr, "layerlens: render is not implemented yet\n"); return 1; }; });
}

}  // namespace ll::cli
