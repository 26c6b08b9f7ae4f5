// Placeholder for `layerlens convert`; replaced by the module that owns it.
#include "app/cli/commands.hpp"

namespace ll::cli {

void addConvertCommand(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("convert", "(not implemented yet)");
  sub->callback([&ctx] { ctx.run = [] { std::fprintf(stderr, "layerlens: convert is not implemented yet\n"); return 1; }; });
}

}  // namespace ll::cli
