#pragma once
// Gesture events + mouse + keys -> ViewState. The viewer translates GLFW events into these calls
// (positions in normalized window coordinates: x right, y down, [0,1]); the CLI replays
// recordings through the same code (replay_session.hpp), so both move the view identically.
//
// Mouse: left drag = trackball rotation of the model; right drag (or shift + left) = pan;
// wheel = zoom; ctrl + wheel = lens radius; the active lens follows the cursor while `l` is held
// (keyDown/keyUp) or after `L` toggles it. Keys: `[` / `]` previous / next layer, `r` reset view,
// `m` next lens mode, `s` lens shape, `n` add a lens, `x` remove the active lens, Tab next lens,
// `+` / `-` lens radius.
#include "app/controller/view_state.hpp"
#include "gesture/gesture_event.hpp"

namespace ll::app {

struct ControllerParams {
  double rotationGain = 1.0;     // model turns by gain * the palm's turn
  double translationGain = 1.0;  // mm of model per mm of palm
  double zoomPerWheelStep = 1.1;
  double lensRadiusPerStep = 1.1;
  double minLensRadius = 0.02, maxLensRadius = 0.5;
  double panMmPerScreen = 200;   // mm of pan for a drag across the whole window
  bool wrapLayers = true;        // ] on the last layer goes to the first
  // Bounds on what one gesture event (one hand frame) may do to the model pose, after the gains:
  // a tracking glitch that passes the client's checks (a wild palm, a hand that jumps) moves the
  // view by at most this much. 15 degrees and 30 mm per frame are 1650 degrees/s and 3.3 m/s at
  // 110 fps (555 degrees/s, 1.1 m/s at a slow service's 37 fps): beyond what a hand does.
  double maxRotationPerEventDeg = 15;
  double maxTranslationPerEventMm = 30;
};

// Gesture events the controller did not apply as they came (see ControllerParams' bounds).
struct ControllerCounters {
  long ignored = 0;  // events with a non-finite number: dropped
  long clamped = 0;  // model events beyond a per-event bound: applied at the bound
};

enum class MouseButton { Left, Right, Middle };
struct Modifiers {
  bool shift = false, ctrl = false, alt = false;
};

class Controller {
 public:
  explicit Controller(ControllerParams p = {}, ViewState initial = {});

  const ViewState& state() const { return s_; }
  ViewState& state() { return s_; }
  void setLayerCount(int n);
  void setViewport(int width, int height);  // for the trackball's aspect ratio
  void reset();                             // back to the initial state (keeps layerCount)

  // Applies one event from the recognizer. Never lets a NaN into the state; a model event
  // changes the pose by at most the per-event bounds (ControllerParams).
  void apply(const gesture::GestureEvent& e);
  const ControllerCounters& counters() const { return counters_; }

  void mouseDown(MouseButton b, double x, double y, Modifiers m = {});
  void mouseMove(double x, double y, Modifiers m = {});
  void mouseUp(MouseButton b);
  void wheel(double steps, Modifiers m = {});  // +1 per notch away from the user
  void keyDown(char key, Modifiers m = {});
  void keyUp(char key);

  void stepLayer(int delta);

 private:
  Vec3 trackballPoint(double x, double y) const;
  LensState& lens();

  ControllerParams p_;
  ViewState initial_, s_;
  double aspect_ = 1;
  bool rotating_ = false, panning_ = false, followHeld_ = false;
  double lastX_ = 0, lastY_ = 0;
  ControllerCounters counters_;
};

}  // namespace ll::app
