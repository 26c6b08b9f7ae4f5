#pragma once
// The GUI thread's state: its working copy of the render snapshot plus what only the GUI needs.
// Panels edit it and call touch(); the main loop submits a copy to the render thread once per
// frame when something changed.
#include <array>
#include <chrono>
#include <string>
#include <vector>

#include "app/controller/controller.hpp"
#include "app/viewer/core/clip_tool.hpp"
#include "app/viewer/core/render_snapshot.hpp"
#include "app/viewer/core/render_worker.hpp"
#include "app/viewer/core/scene.hpp"
#include "app/viewer/core/session.hpp"
#include "gesture/hand_frame.hpp"
#include "gesture/leap_client.hpp"

namespace ll::app {

struct HandStatus {
  std::string source = "none";  // "replay FILE", "live URL", "none"
  bool connected = false;
  int handsSeen = 0;
  std::string leftPose = "-", rightPose = "-";
  gesture::HandFrame last;       // newest frame (for the skeleton overlay)
  bool haveFrame = false;
  std::uint64_t framesIn = 0;
  double replayProgress = 0;     // 0..1 of the recording
  bool live = false;             // a live service: the two below are meaningful
  gesture::StreamState streamState = gesture::StreamState::Idle;
  gesture::LeapClientStats stream;  // reconnects, dropped and rejected frames
};

struct GuiStats {
  double guiFps = 0, guiFrameMs = 0;
  WorkerStats worker;
  std::string renderer;
};

struct GuiState {
  // The view (model pose, camera, lenses, layer) lives in the controller, shared with the CLI's
  // replay; the rest of the next snapshot (TF, settings) is edited here.
  Controller controller;
  RenderSnapshot edit;           // working copy: tf, settings, progressive options
  std::vector<std::uint8_t> bandVisible;  // per band
  bool dirty = true;             // something changed since the last submit
  void touch() { dirty = true; }
  void touchTf() { dirty = true; ++edit.tfGeneration; }

  const Scene* scene = nullptr;
  int editBand = 0;              // band selected in the TF editor
  render::Projection projection = render::Projection::Perspective;
  bool showUi = true;
  bool showSkeleton = true;
  std::string tfPath = "transfer_function.json";
  std::string presetName;
  std::string message;           // one status line (saved files, errors)
  bool screenshotRequested = false;
  bool resetViewRequested = false;
  HandStatus hands;
  GuiStats stats;

  // Slice panes, cursor and layout (app/viewer/core/slice_view.hpp); panels edit them directly.
  SliceState slices;
  std::uint64_t cursorGeneration = 0;  // increases when the cursor moves (look here follows it)
  void moveCursor(const Vec3& world) {
    slices.cursor = world;
    ++cursorGeneration;
  }
  // Files: the session path field, the open-file dialog and the recent files.
  std::string sessionPath = "session.json";
  bool sessionSaveRequested = false, sessionLoadRequested = false;
  std::string openRequested;      // a path to open (dialog, drop, recent list); empty: none
  std::vector<std::string> recent;  // most recent first
  bool fileDialogOpen = false;
  std::string dialogFolder;       // the folder the dialog lists
  std::string dialogPath;         // the path field (a file or a folder to open)
  std::string alert;              // a file that could not be opened: shown in the window until dismissed
  // Movies (the Session panel): a turntable of the view or the hand replay, to an MP4.
  std::string moviePath = "layerlens-movie.mp4";
  int movieFrames = 120, movieFps = 30;
  enum class MovieRequest { None, Turntable, Replay } movieRequested = MovieRequest::None;
  bool haveReplay = false;        // a --replay recording is loaded (the replay movie is possible)
  // Clip planes: the panel's controls (edit.settings.clip is made from them) and the clip tool:
  // while it is on, a left drag in the 3D view moves the active plane (shift + drag turns it).
  ClipUis clipUi{};
  bool clipTool = false;
  int activeClip = 0;
  bool clipDragging = false;         // a drag of the active plane is under way
  Vec3 viewDirectionModel{0, 1, 0};  // towards the eye, in the volume's frame (a plane facing the view)
};

}  // namespace ll::app
