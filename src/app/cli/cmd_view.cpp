// `layerlens view INPUT [viewer options]`: runs the desktop viewer. The CLI never links GLFW or
// ImGui; the viewer is its own executable, layerlens-viewer, looked up next to this binary.
// The options are parsed here first with the viewer's own parser (app/viewer/core, no GLFW), so
// `layerlens view --help` works and bad options exit 2 even where the viewer was not built;
// then every argument after `view` is passed through unchanged.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "app/cli/commands.hpp"
#include "app/viewer/core/viewer_options.hpp"
#include "core/install_paths.hpp"

namespace ll::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kViewerName = "layerlens-viewer";

// Where this executable lives: /proc/self/exe (immune to a relative argv[0] or PATH lookup).
fs::path selfDir(const std::string& argv0) {
  if (fs::path d = executableDir(); !d.empty()) return d;
  std::error_code ec;
  return fs::absolute(argv0, ec).parent_path();
}

bool isExecutable(const fs::path& p) { return !p.empty() && ::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p); }

// The viewer executable, or empty. LAYERLENS_VIEWER_EXE overrides the search (tests, packagers).
fs::path findViewer(const std::string& argv0) {
  if (const char* e = std::getenv("LAYERLENS_VIEWER_EXE"); e && *e) return isExecutable(e) ? fs::path(e) : fs::path();
  // Installed and in the build tree alike, the viewer sits beside `layerlens` in bin/.
  const fs::path c = selfDir(argv0) / kViewerName;
  return isExecutable(c) ? c : fs::path();
}

}  // namespace

void addViewCommand(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("view", "Open the desktop viewer (layerlens view --help lists its options)");
  // Everything after `view` belongs to the viewer, --help included.
  sub->prefix_command();
  sub->set_help_flag();
  sub->callback([sub, &ctx] {
    std::vector<std::string> args = sub->remaining();
    ctx.run = [args, &ctx]() -> int {
      std::vector<const char*> check = {"layerlens view"};
      for (const auto& a : args) check.push_back(a.c_str());
      if (!app::parseViewerOptions(int(check.size()), check.data())) return 0;  // --help, --version
      fs::path viewer = findViewer(ctx.argv0);
      if (viewer.empty()) {
        std::fprintf(stderr,
                     "layerlens: view: the viewer (%s) was not built: it needs GLFW 3, Dear ImGui and libepoxy "
                     "(libglfw3-dev libimgui-dev libepoxy-dev); install them and rebuild with -DLAYERLENS_VIEWER=ON\n",
                     kViewerName);
        return 2;
      }
      std::vector<std::string> all = {viewer.string()};
      if (ctx.threads > 0) {
        all.push_back("--threads");
        all.push_back(std::to_string(ctx.threads));
      }
      all.insert(all.end(), args.begin(), args.end());
      std::vector<char*> argv;
      for (auto& a : all) argv.push_back(a.data());
      argv.push_back(nullptr);
      std::fflush(nullptr);
      ::execv(viewer.c_str(), argv.data());
      std::fprintf(stderr, "layerlens: view: cannot run %s: %s\n", viewer.c_str(), std::strerror(errno));
      return 2;
    };
  });
}

}  // namespace ll::cli
