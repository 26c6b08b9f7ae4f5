// Placeholder for `layerlens info`; replaced by the module that owns it.
#include "app/cli/commands.hpp"

namespace ll::cli {

void addInfoCommand(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("info", "(not implemented yet)");
  sub->callback([&ctx] { ctx.run = [] { std::fprintf(stderr, "layerlens: info is not implemented yet\n"); return 1; }; });
}

}  // namespace ll::cli
