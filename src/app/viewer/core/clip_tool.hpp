#pragma once
// Clip planes as the viewer edits them: the panel's controls (ClipUi) and the renderer's planes
// (render::ClipPlane) converted both ways, and the direct manipulation in the 3D view: a mouse
// drag moves a plane along its normal by the motion projected onto the normal's direction on
// the screen, a drag with a modifier turns it; the plane's outline (its cut through the volume
// box) is what the view draws while it is dragged.
//
// Frames: planes live in the volume's own world frame (RAS+ mm before the model pose, so they
// turn with the head); the view's camera is in the displayed world frame, worldFromModel maps
// the first to the second. Mouse motion is in pixels of the 3D view's render image (x right,
// y down), the camera's width x height.
#include <array>
#include <vector>

#include "core/math.hpp"
#include "render/kernel/render_params.hpp"

namespace ll::app {

// One plane's controls in the Rendering panel.
struct ClipUi {
  bool on = false;
  int axis = 0;              // 0 x (R-L), 1 y (A-P), 2 z (S-I), 3 free (normal freeNormal)
  bool flip = false;         // keep the other side
  float position = 0;        // mm along the axis (free: from the volume's centre along freeNormal)
  Vec3 freeNormal{0, 1, 0};  // axis 3: the plane's normal (volume frame, unit)
};
using ClipUis = std::array<ClipUi, render::kMaxClipPlanes>;

// The kernel's plane for the controls: points p with dot(normal, p) >= offset are kept.
render::ClipPlane clipPlaneOf(const ClipUi& u, const Box& volumeBounds);
// Every plane that is on, in order.
render::ClipPlanes clipPlanesOf(const ClipUis& ui, const Box& volumeBounds);
// The controls for a plane: an axis-aligned normal becomes that axis (flipped when negative),
// any other a free plane. clipPlaneOf(clipUiOf(p, b), b) == p up to rounding.
ClipUi clipUiOf(const render::ClipPlane& p, const Box& volumeBounds);
// The position slider's range: the box's extent along the axis (free: half its diagonal about
// the centre), so a plane can sweep the whole volume and no further.
void clipPositionRange(const ClipUi& u, const Box& volumeBounds, float& lo, float& hi);

// The clip tool turned on with its plane off: the plane comes on facing the viewer (towardsEye,
// volume frame) through the volume's centre, cutting away the near half. Returns whether it did.
bool startClipPlane(ClipUi& u, const Vec3& towardsEye);

// What the 3D view showed while the mouse moved.
struct ClipDragView {
  render::Camera camera;                   // displayed world frame; width x height: the render image
  Mat4 worldFromModel = Mat4::identity();  // the model pose
};

// The point a plane is handled by: its point nearest the volume's centre (volume frame).
Vec3 clipPlaneAnchor(const render::ClipPlane& p, const Box& volumeBounds);

// Mouse motion (dx, dy render pixels) -> how far (mm) the plane moves along its normal: the
// motion's component along the screen direction of the normal at the anchor, divided by the
// pixels one mm of the normal covers there, so the plane follows the mouse. When the normal
// points (nearly) along the view, its screen direction means nothing: then dragging up pushes
// the plane away from the viewer, at the anchor depth's mm per pixel.
double clipDragOffsetMm(const ClipDragView& view, const render::ClipPlane& plane, const Box& volumeBounds,
                        double dx, double dy);
// Moves the controls' plane by mm along its normal (the position clamped to its range).
void moveClipUi(ClipUi& u, double mm, const Box& volumeBounds);

// Mouse motion -> the plane turned about its anchor: dx about the view's up axis, dy about the
// view's right axis (the plane's normal follows the mouse as a trackball would), degPerPixel a
// pixel. The result is a free plane through the same anchor.
render::ClipPlane rotateClipPlane(const ClipDragView& view, const render::ClipPlane& plane,
                                  const Box& volumeBounds, double dx, double dy, double degPerPixel = 0.4);

// The plane's cut through the box (volume frame): the corners of the convex polygon in order
// around the normal, 3 to 6 of them; empty when the plane misses the box.
std::vector<Vec3> clipPlaneOutline(const render::ClipPlane& plane, const Box& volumeBounds);

}  // namespace ll::app
