#pragma once
// The one view state the viewer and the CLI share: what the user has done to the view, in
// numbers a renderer can take. Free of GUI (GLFW/ImGui) and renderer types on purpose: the
// viewer maps its input events to Controller calls, the renderer maps a ViewState to its own
// Camera/RenderSettings with cameraPose() and worldFromVolume() below.
#include <vector>

#include "core/math.hpp"
#include "gesture/quat.hpp"

namespace ll::app {

using gesture::Quat;

enum class LensShape { Circle, Rectangle };
// Select: only the selected layer inside the lens; CutAway: layers outside the selected one are
// removed inside the lens; XRay: the selected layer drawn over a faint context.
enum class LensMode { Select, CutAway, XRay };

inline const char* lensModeName(LensMode m) {
  return m == LensMode::Select ? "select" : (m == LensMode::CutAway ? "cutaway" : "xray");
}

struct LensState {
  // Normalized screen coordinates: x right, y DOWN, both in [0,1] across the image; the radius
  // (half the side for rectangles) is a fraction of the image's SHORTER side, so the same state
  // fits any image size. In pixels: cx = x*W, cy = y*H, r = radius*min(W,H).
  double x = 0.5, y = 0.5, radius = 0.2;
  LensShape shape = LensShape::Circle;
  LensMode mode = LensMode::Select;
  double softBorder = 0.1;  // width of the blend at the rim, as a fraction of the radius
  int layer = 0;            // index of the layer (band) this lens shows
  bool enabled = true;
  // Depth range of the ROI in mm of view depth (as ll::Lens); depthFar <= depthNear: the whole cone.
  double depthNear = 0, depthFar = 0;
};

struct ModelPose {
  // displayed = centre + translation + rotation * (p - centre), p in world mm (RAS+), centre =
  // the volume's centre. Rotation and translation are in world coordinates.
  Quat rotation;
  Vec3 translation;
};

struct CameraState {
  // Orbit camera about the (panned) volume centre. azimuth 0, elevation 0 looks at the face
  // (from anterior, +y), up = superior (+z); azimuth turns about +z, elevation raises the eye.
  double azimuthDeg = 0, elevationDeg = 0;
  double zoom = 1;            // 1: the volume's bounding sphere fills the view height
  double panX = 0, panY = 0;  // mm, in the view plane (x right, y up)
  double fovYDeg = 30;
};

struct ViewState {
  ModelPose model;
  CameraState camera;
  std::vector<LensState> lenses{LensState{}};
  int activeLens = 0;
  int layer = 0;       // the selected layer (the active lens's layer)
  int layerCount = 3;  // e.g. CSF, GM, WM for a layered MRI; the CT preset's band count
  bool lensFollowsCursor = false;
};

// What a renderer needs for the camera, derived from a ViewState and the volume's world bounds.
struct CameraPose {
  Vec3 eye, target, up;  // world mm
  double fovYDeg = 30;
  Mat4 viewFromWorld;    // view frame: x right, y up, z towards the viewer (OpenGL-like)
};
CameraPose cameraPose(const CameraState& cam, const Box& volumeWorldBounds);

// Rotation (world -> view) of the camera alone, without the eye position.
Quat viewFromWorldRotation(const CameraState& cam);

// The model pose as a matrix: displayed world point = worldFromVolume * original world point.
Mat4 worldFromVolume(const ModelPose& pose, const Vec3& volumeCentreWorld);

}  // namespace ll::app
