#include "app/viewer/core/viewer_options.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "core/error.hpp"
#include "core/names.hpp"
#include "core/version.hpp"
#include "scene/parse.hpp"
#include "scene/read_options_cli.hpp"

namespace ll::app {

std::optional<ViewerOptions> parseViewerOptions(int argc, const char* const* argv) {
  ViewerOptions o;
  CLI::App app{"LayerLens viewer: look into a head CT or brain MRI through a lens", "layerlens view"};
  app.set_version_flag("--version", std::string("layerlens-viewer ") + ll::kVersion);
  app.add_option("INPUT", o.input,
                 "Volume (NIfTI, NRRD, MHA, RAW, .inv3), DICOM folder, `layerlens mri` folder, or layers.nii.gz "
                 "(optional with --session)");
  app.add_option("--session", o.session, "Open a saved session (JSON: input, TF, lenses, camera, cursor, layout)")
      ->check(CLI::ExistingFile);
  app.add_option("--drop", o.drop,
                 "Open this file after the first frame as if it were dropped on the window (a file that cannot be "
                 "read shows a message; the viewer keeps running)");
  app.add_flag("--look-here", o.lookHere, "The active lens follows the cursor (its centre and depth range; key o)");
  std::string clipDrag;
  app.add_option("--clip-drag", clipDrag,
                 "DX,DY: after the first frame turn the clip tool on (key k) and drag its plane by DX,DY pixels of the "
                 "3D view's image, as a mouse drag would (scripts, tests)");
  app.add_flag("--sweep-cursor", o.sweepCursor,
               "Move the cursor through the volume every frame, as a mouse drag would (to measure the frame rate)");
  app.add_flag("--print-stats", o.printStats, "Print the window's frame rate statistics when the viewer exits");
  std::string layout, convention;
  app.add_option("--layout", layout, "Panes: " + choiceList(kLayoutNames) + " (3d; slices: axial, coronal, sagittal; "
                                     "quad: the three slices and 3d)");
  app.add_option("--convention", convention,
                 "Slice orientation: " + choiceList(kConventionNames) + " (radiological: the patient's right on the left)");
  scene::ReadCliOptions read;
  scene::addReadOptions(app, read);
  app.add_option("--tf", o.tf,
                 "Transfer function: preset name, JSON file or 'auto' (default: the input's, as `layerlens info` says)");
  app.add_option("--replay", o.replay, "Play a hand-tracking recording (Leap JSON or JSON lines) in real time")
      ->check(CLI::ExistingFile);
  app.add_option("--replay-speed", o.replaySpeed, "Playback speed factor")->check(CLI::PositiveNumber);
  app.add_flag("--replay-loop", o.replayLoop, "Restart the recording when it ends");
  app.add_option("--leap-url", o.leapUrl, "WebSocket URL of the tracking service (Leap Motion / Ultraleap), or 'off'")
      ->capture_default_str();
  app.add_option("--screenshot", o.screenshot, "Write the window content to this PNG when the viewer exits");
  app.add_option("--exit-after-frames", o.exitAfterFrames, "Exit after N window frames (0: run until closed)")
      ->check(CLI::NonNegativeNumber);
  std::string size;
  app.add_option("--size", size, "Window size WxH, or N for NxN (default 1280x800)");
  app.add_option("--threads", o.threads, "Render threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  std::string isa = "auto";
  app.add_option("--isa", isa,
                 choiceList(render::kSimdLevelNames) +
                     ": instruction set of the CPU renderer (auto: LAYERLENS_ISA, else the best the CPU has)")
      ->capture_default_str();
  app.add_option("--layer", o.layer, "Initial layer inside the lens (band name or index)");
  std::string lens;
  app.add_option("--lens", lens, "Initial lens X,Y,R in pixels of the 3D view's image (its pane in any layout), as `render --lens`");
  app.add_flag("--hide-ui", o.hideUi, "Start with the panels hidden (key h toggles them)");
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
  if (o.input.empty() && o.session.empty())
    throw InputError("command line", "INPUT", "expected an input volume or --session FILE");
  if (!layout.empty()) o.layout = parseName(kLayoutNames, layout, "--layout");
  if (!convention.empty()) o.convention = parseName(kConventionNames, convention, "--convention");
  o.vsync = !noVsync;
  if (!size.empty()) {
    const scene::Size2 sz = scene::parseSize(size, "--size", 64, 16384);
    o.width = sz.width;
    o.height = sz.height;
  }
  if (!lens.empty()) {
    o.lens = scene::parseNumberList(lens, "--lens", "X,Y,R in pixels", 3, 3);
    if (o.lens[0] < 0 || o.lens[1] < 0 || !(o.lens[2] > 0))
      throw InputError("command line", "--lens", "expected X,Y >= 0 and R > 0 pixels, got '" + lens + "'");
  }
  if (!clipDrag.empty()) o.clipDrag = scene::parseNumberList(clipDrag, "--clip-drag", "DX,DY in pixels", 2, 2);
  o.read = scene::toReadOptions(read);
  o.renderMemoryCap = scene::rendererMemoryCap(read);
  // Resolved here, not on the render thread, so that an ISA the CPU lacks is a start-up error.
  o.isa = render::resolveIsa(parseName(render::kSimdLevelNames, isa, "--isa"));
  return o;
}

}  // namespace ll::app
