#pragma once
// Host-side camera construction: named anatomical views, azimuth/elevation/zoom, turntables.
//
// Conventions (world = RAS+ mm: +x patient Right, +y Anterior, +z Superior):
//   anterior   camera in front of the face looking posteriorly (-y), up = superior
//   posterior  camera behind the head looking anteriorly (+y), up = superior
//   left       camera on the patient's left (-x) looking to the right (+x), up = superior
//   right      camera on the patient's right (+x) looking left (-x), up = superior
//   superior   camera above the head looking down (-z), up = anterior
//   inferior   camera below looking up (+z), up = anterior
// Framing follows vtkRenderer::ResetCamera: focal point = the centre of the volume box,
// distance d = r / sin(viewAngle / 2) with r = half the box diagonal, view angle 30 deg, so the
// whole volume fits whatever its orientation. zoom > 1 narrows the view angle (VTK's Zoom) or the
// orthographic height. azimuth rotates the camera about the view-up axis through the focal point
// (right-hand rule, degrees: +90 from anterior moves the camera to the patient's left, as VTK's
// Azimuth);
// elevation then rotates it about the camera's right axis (positive: the camera moves up).
#include <cmath>

#include "core/math.hpp"
#include "core/names.hpp"
#include "render/kernel/frame.hpp"
#include "render/kernel/render_params.hpp"

namespace ll::render {

enum class NamedView : int { Anterior, Posterior, Left, Right, Superior, Inferior };
// What users type (--view, the viewer): the anatomical names first, then their aliases.
inline constexpr NameEntry<NamedView> kNamedViewNames[] = {
    {"anterior", NamedView::Anterior}, {"posterior", NamedView::Posterior}, {"left", NamedView::Left},
    {"right", NamedView::Right},       {"superior", NamedView::Superior},   {"inferior", NamedView::Inferior},
    {"front", NamedView::Anterior},    {"back", NamedView::Posterior},      {"top", NamedView::Superior},
    {"bottom", NamedView::Inferior}};

struct ViewSpec {
  NamedView view = NamedView::Anterior;
  double azimuthDeg = 0.0, elevationDeg = 0.0, zoom = 1.0;
  Projection projection = Projection::Perspective;
  int width = 512, height = 512;
  double viewAngleDeg = 30.0;
};

// Direction from the focal point to the camera, and view-up, for a named view (world frame).
inline void namedViewAxes(NamedView v, Vec3& toCamera, Vec3& up) {
  switch (v) {
    case NamedView::Anterior: toCamera = {0, 1, 0}; up = {0, 0, 1}; return;
    case NamedView::Posterior: toCamera = {0, -1, 0}; up = {0, 0, 1}; return;
    case NamedView::Left: toCamera = {-1, 0, 0}; up = {0, 0, 1}; return;
    case NamedView::Right: toCamera = {1, 0, 0}; up = {0, 0, 1}; return;
    case NamedView::Superior: toCamera = {0, 0, 1}; up = {0, 1, 0}; return;
    case NamedView::Inferior: toCamera = {0, 0, -1}; up = {0, 1, 0}; return;
  }
  toCamera = {0, 1, 0};
  up = {0, 0, 1};
}

// Rodrigues rotation of v about the unit axis a by angle (radians).
inline Vec3 rotateAbout(Vec3 v, Vec3 a, double angle) {
  double c = std::cos(angle), s = std::sin(angle);
  return v * c + cross(a, v) * s + a * (dot(a, v) * (1.0 - c));
}

// Rotation matrix (about the origin) from an axis and an angle.
inline Mat4 rotationMatrix(Vec3 axis, double angle) {
  axis = normalize(axis);
  Mat4 r = Mat4::identity();
  Vec3 ex = rotateAbout({1, 0, 0}, axis, angle), ey = rotateAbout({0, 1, 0}, axis, angle),
       ez = rotateAbout({0, 0, 1}, axis, angle);
  for (int i = 0; i < 3; ++i) {
    r.m[i][0] = ex[i];
    r.m[i][1] = ey[i];
    r.m[i][2] = ez[i];
  }
  return r;
}

// The model pose the gesture controller drives: rotate by `rotation` (a pure rotation matrix)
// about `centreModel` (the volume centre, model frame), then translate by `translation` (mm).
inline Mat4 poseAboutCentre(const Mat4& rotation, Vec3 centreModel, Vec3 translation) {
  return Mat4::translation(centreModel + translation) * rotation * Mat4::translation(-centreModel);
}

// Centre and bounding radius (half the diagonal of the voxel-centre box) in the model frame.
inline void volumeSphere(const VolumeGeometry& g, Vec3& centre, double& radius) {
  Vec3 hi{double(g.nx - 1), double(g.ny - 1), double(g.nz - 1)};
  centre = g.worldFromVoxel.transformPoint(hi * 0.5);
  Vec3 diag = g.worldFromVoxel.transformVector(hi);
  radius = 0.5 * length(diag);
  if (!(radius > 0.0)) radius = 1.0;
}

inline Camera lookAt(Vec3 eye, Vec3 focal, Vec3 upHint, Projection proj, double tanHalf, double orthoHalf, int w, int h) {
  Camera c;
  c.projection = proj;
  Vec3 fwd = normalize(focal - eye);
  Vec3 right = normalize(cross(fwd, upHint));
  if (length(right) < 1e-9) right = normalize(cross(fwd, Vec3{1, 0, 0}));
  Vec3 up = cross(right, fwd);
  c.forward = Vec3f(fwd);
  c.right = Vec3f(right);
  c.up = Vec3f(up);
  c.tanHalfFovY = float(tanHalf);
  c.orthoHalfHeight = float(orthoHalf);
  c.width = w;
  c.height = h;
  // Orthographic: the image plane sits where the perspective eye would (in front of the box).
  c.position = Vec3f(eye);
  return c;
}

// A camera for a named view of the volume (at its default pose; pass the pose's centre shift
// by rendering with worldFromModel). focalWorld lets a caller orbit another point.
inline Camera makeViewCamera(const ViewSpec& s, const VolumeGeometry& g, const Mat4& worldFromModel = Mat4::identity()) {
  Vec3 centreModel;
  double r;
  volumeSphere(g, centreModel, r);
  Vec3 focal = worldFromModel.transformPoint(centreModel);
  Vec3 toCam, up;
  namedViewAxes(s.view, toCam, up);
  const double deg = 3.14159265358979323846 / 180.0;
  toCam = rotateAbout(toCam, up, s.azimuthDeg * deg);
  Vec3 right = normalize(cross(-toCam, up));
  toCam = rotateAbout(toCam, right, -s.elevationDeg * deg);
  up = rotateAbout(up, right, -s.elevationDeg * deg);
  double half = 0.5 * s.viewAngleDeg * deg;
  double dist = r / std::sin(half);
  double zoom = s.zoom > 0.0 ? s.zoom : 1.0;
  return lookAt(focal + toCam * dist, focal, up, s.projection, std::tan(half) / zoom, r / zoom, s.width, s.height);
}

}  // namespace ll::render
