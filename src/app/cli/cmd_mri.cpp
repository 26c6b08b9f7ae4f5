// Placeholder for `layerlens mri`; replaced by the module that owns it.
#include "app/cli/commands.hpp"

namespace ll::cli {

void addMriCommand(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("mri", "(not implemented yet)");
  sub->callback([&ctx] { ctx.run = [] { std::fprintf(stderr, "layerlens: mri is not implemented yet\n"); return 1; }; });
}

}  // namespace ll::cli
