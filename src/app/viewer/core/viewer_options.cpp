#include "app/viewer/core/viewer_options.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "core/error.hpp"
#include "core/version.hpp"

namespace ll::app {

std::optional<ViewerOptions> parseViewerOptions(int argc, const char* const* argv) {
  ViewerOptions o;
  CLI::App app{"LayerLens viewer: look into a head CT or brain MRI through a lens", "layerlens view"};
  app.set_version_flag("--version", std::string("layerlens-viewer ") + ll::kVersion);
  app.add_option("PATH", o.input, "Volume (NIfTI, NRRD, MHA, RAW, .inv3), DICOM folder, or a `layerlens mri` folder")
      ->required();
  app.add_option("--tf", o.tf, "Transfer function: preset name or JSON file (default: the scene's own, or automatic)");
  app.add_option("--replay", o.replay, "Play a hand-tracking recording (Leap JSON or JSON lines) in real time")
      ->check(CLI::ExistingFile);
  app.add_option("--replay-speed", o.replaySpeed, "Playback speed factor")->check(CLI::PositiveNumber);
  app.add_flag("--replay-loop", o.replayLoop, "Restart the recording when it ends");
  app.add_option("--leap", o.leapUrl, "Live Leap Motion / Ultraleap WebSocket URL, or 'off'");
  app.add_option("--screenshot", o.screenshot, "Write the window content to this PNG when the viewer exits");
  app.add_option("--exit-after-frames", o.exitAfterFrames, "Exit after N window frames (0: run until closed)")
      ->check(CLI::NonNegativeNumber);
  std::string size;
  app.add_option("--size", size, "Window size WxH (default 1280x800)");
  app.add_option("--threads", o.threads, "Render threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  app.add_option("--layer", o.layer, "Initial layer inside the lens (band name or index)");
  app.add_option("--lens", o.lens, "Initial lens X,Y,R: centre in [0,1] of the view, radius as a fraction of its height")
      ->delimiter(',')
      ->expected(3);
  app.add_flag("--hide-ui", o.hideUi, "Start with the panels hidden (Tab toggles them)");
  bool noVsync = false;
  app.add_flag("--no-vsync", noVsync, "Do not wait for the display's refresh");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return std::nullopt;
  } catch (const CLI::CallForVersion&) {
    std::printf("layerlens-viewer %s\n", ll::kVersion);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    throw InputError("command line", "", e.what());
  }
  o.vsync = !noVsync;
  if (!size.empty()) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 64 ||
        h < 64 || w > 16384 || h > 16384)
      throw InputError("command line", "--size", "expected WxH with 64 <= W, H <= 16384, got '" + size + "'");
    o.width = w;
    o.height = h;
  }
  if (!o.lens.empty()) {
    if (o.lens[0] < 0 || o.lens[0] > 1 || o.lens[1] < 0 || o.lens[1] > 1 || o.lens[2] <= 0 || o.lens[2] > 1)
      throw InputError("command line", "--lens", "expected X,Y in [0,1] and R in (0,1]");
  }
  return o;
}

}  // namespace ll::app
