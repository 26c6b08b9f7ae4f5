#pragma once
// Command-line options of layerlens-viewer (also reached as `layerlens view ...`).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ll::app {

struct ViewerOptions {
  std::filesystem::path input;        // volume file, DICOM folder or `layerlens mri` output folder
  std::string tf;                     // preset name or JSON path; empty: the scene's own / automatic
  std::filesystem::path replay;       // hand-tracking recording played in real time
  double replaySpeed = 1.0;           // playback speed factor
  bool replayLoop = false;            // start the recording again when it ends
  std::string leapUrl = "ws://127.0.0.1:6437/v6.json";  // live service; "off" disables it
  std::filesystem::path screenshot;   // written (PNG) when the viewer exits
  std::int64_t exitAfterFrames = 0;   // 0: run until the window is closed
  int width = 1280, height = 800;     // window size in screen coordinates
  int threads = 0;                    // render threads (0 = all cores)
  std::string layer;                  // initial layer (band name or index)
  std::vector<double> lens;           // initial lens: x,y (normalized 0..1), radius (fraction of height)
  bool hideUi = false;                // no panels (a clean image; the lens outline stays)
  bool vsync = true;
};

// Parses argv (argv[0] is the program). Returns nullopt after printing help or version (exit 0);
// throws ll::InputError on bad options (exit 2).
std::optional<ViewerOptions> parseViewerOptions(int argc, const char* const* argv);

}  // namespace ll::app
