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

  void apply(const gesture::GestureEvent& e);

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
};

}  // namespace ll::app
