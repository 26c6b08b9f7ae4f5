#pragma once
// Command-line options of layerlens-viewer (also reached as `layerlens view ...`).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/viewer/core/slice_view.hpp"
#include "gesture/leap_client.hpp"
#include "io/volume_io.hpp"
#include "render/cpu/isa.hpp"

namespace ll::app {

struct ViewerOptions {
  std::filesystem::path input;        // volume file, DICOM folder or `layerlens mri` output folder
  io::ReadOptions read;               // --frame, --raw-*, --dicom-*, --mem-cap-gib (as every command)
  std::uint64_t renderMemoryCap = 0;  // --mem-cap-gib for the renderers too (scene::rendererMemoryCap; 0: not given)
  std::string tf;                     // preset name, JSON path or "auto"; empty: the input's default
  std::filesystem::path replay;       // hand-tracking recording played in real time
  double replaySpeed = 1.0;           // playback speed factor
  bool replayLoop = false;            // start the recording again when it ends
  std::string leapUrl = gesture::LeapClientOptions{}.url;  // live service (--leap-url); "off" disables it
  std::filesystem::path screenshot;   // written (PNG) when the viewer exits
  std::int64_t exitAfterFrames = 0;   // 0: run until the window is closed
  int width = 1280, height = 800;     // window size in screen coordinates
  int threads = 0;                    // render threads (0 = all cores)
  render::SimdLevel isa = render::SimdLevel::Auto;  // --isa / LAYERLENS_ISA, resolved (render/cpu/isa.hpp)
  std::string layer;                  // initial layer (band name or index)
  std::vector<double> lens;           // initial lens X,Y,R in pixels of the 3D view's image (as `render --lens`)
  bool hideUi = false;                // no panels (a clean image; the lens outline stays)
  bool vsync = true;
  Layout layout = Layout::ThreeD;     // --layout 3d|slices|quad
  Convention convention = Convention::Radiological;  // --convention radiological|neurological
  std::filesystem::path session;      // --session FILE: open a saved view (its input replaces INPUT)
  std::filesystem::path drop;         // --drop FILE: handled as a file dropped on the window (tests, scripts)
  std::vector<double> clipDrag;       // --clip-drag DX,DY: the clip tool's drag after the first frame (scripts, tests)
  bool lookHere = false;              // --look-here: the active lens follows the cursor from the start
  bool sweepCursor = false;           // --sweep-cursor: the cursor moves every frame, as a drag would (benchmarks)
  bool printStats = false;            // --print-stats: the window's frame statistics on stdout at exit
};

// Parses argv (argv[0] is the program). Returns nullopt after printing help or version (exit 0);
// throws ll::InputError on bad options (exit 2).
std::optional<ViewerOptions> parseViewerOptions(int argc, const char* const* argv);

}  // namespace ll::app
