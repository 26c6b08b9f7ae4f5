#include "app/viewer/core/clip_tool.hpp"

#include <algorithm>
#include <cmath>

#include "render/kernel/lens_classifier.hpp"
#include "scene/clip.hpp"

namespace ll::app {

namespace {
Vec3 axisVector(int a) { return {a == 0 ? 1.0 : 0.0, a == 1 ? 1.0 : 0.0, a == 2 ? 1.0 : 0.0}; }

// Rodrigues' rotation of v about the unit axis k by angle radians.
Vec3 rotateAbout(const Vec3& v, const Vec3& k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + cross(k, v) * s + k * (dot(k, v) * (1.0 - c));
}

// A volume-frame point on the render image (false behind the eye).
bool project(const ClipDragView& v, const Vec3& model, double& px, double& py, double& depth) {
  float x, y, z;
  if (!render::projectToImage(v.camera, Vec3f(v.worldFromModel.transformPoint(model)), x, y, z)) return false;
  px = x;
  py = y;
  depth = z;
  return true;
}

// Millimetres one image pixel spans across the view at a view depth.
double mmPerPixelAt(const render::Camera& cam, double depth) {
  const double h = std::max(1, cam.height);
  return cam.projection == render::Projection::Perspective ? 2.0 * depth * double(cam.tanHalfFovY) / h
                                                           : 2.0 * double(cam.orthoHalfHeight) / h;
}
}  // namespace

render::ClipPlane clipPlaneOf(const ClipUi& u, const Box& b) {
  render::ClipPlane p;
  if (u.axis < 3) {
    p.normal = Vec3f(axisVector(u.axis));
    p.offset = u.position;
  } else {  // through the centre, shifted along the normal: what `render --clip` means
    p = scene::clipPlaneOf(scene::CentredClip{normalize(u.freeNormal), double(u.position)}, b);
  }
  if (u.flip) {
    p.normal = -p.normal;
    p.offset = -p.offset;
  }
  return p;
}

render::ClipPlanes clipPlanesOf(const ClipUis& ui, const Box& b) {
  render::ClipPlanes c;
  for (const ClipUi& u : ui)
    if (u.on && c.count < render::kMaxClipPlanes) c.planes[c.count++] = clipPlaneOf(u, b);
  return c;
}

ClipUi clipUiOf(const render::ClipPlane& p, const Box& b) {
  ClipUi u;
  u.on = true;
  const Vec3 n = normalize(Vec3(p.normal));
  for (int a = 0; a < 3; ++a)
    if (std::fabs(std::fabs(n[a]) - 1.0) < 1e-6) {
      u.axis = a;
      u.flip = n[a] < 0;
      u.position = float(u.flip ? -double(p.offset) : double(p.offset));
      return u;
    }
  u.axis = 3;
  u.freeNormal = n;
  u.position = float(double(p.offset) - dot(n, b.center()));
  return u;
}

void clipPositionRange(const ClipUi& u, const Box& b, float& lo, float& hi) {
  if (u.axis < 3) {
    lo = float(b.lo[u.axis]);
    hi = float(b.hi[u.axis]);
  } else {
    hi = 0.5f * float(length(b.size()));
    lo = -hi;
  }
}

bool startClipPlane(ClipUi& u, const Vec3& towardsEye) {
  if (u.on) return false;
  u = ClipUi{};
  u.on = true;
  u.axis = 3;
  u.freeNormal = normalize(towardsEye);
  u.flip = true;  // the normal points at the eye: flipped, the far half is kept
  return true;
}

Vec3 clipPlaneAnchor(const render::ClipPlane& p, const Box& b) {
  const Vec3 n = normalize(Vec3(p.normal));
  const Vec3 c = b.center();
  return c - n * (dot(n, c) - double(p.offset));
}

double clipDragOffsetMm(const ClipDragView& v, const render::ClipPlane& plane, const Box& b, double dx,
                        double dy) {
  const Vec3 n = normalize(Vec3(plane.normal));
  const Vec3 a = clipPlaneAnchor(plane, b);
  // The normal's screen direction: the anchor and a point a little along the normal, projected
  // (a short step, so perspective's foreshortening is the local one).
  const double h = std::max(1e-3, 1e-3 * length(b.size()));
  double x0, y0, z0, x1, y1, z1;
  if (!project(v, a, x0, y0, z0) || !project(v, a + n * h, x1, y1, z1)) return 0.0;
  const double sx = (x1 - x0) / h, sy = (y1 - y0) / h;  // pixels per mm of the normal
  const double s2 = sx * sx + sy * sy;
  const double mmPerPx = mmPerPixelAt(v.camera, z0);
  // A normal within about 15 degrees of the view direction (its screen length under a quarter of
  // a perpendicular mm's) has no usable screen direction.
  const double perpendicular = 1.0 / mmPerPx;
  if (s2 > 0.0625 * perpendicular * perpendicular) return (dx * sx + dy * sy) / s2;
  const Vec3 nWorld = v.worldFromModel.transformVector(n);
  const double away = dot(nWorld, Vec3(v.camera.forward)) >= 0 ? 1.0 : -1.0;  // +n goes away from the eye
  return -dy * mmPerPx * away;
}

void moveClipUi(ClipUi& u, double mm, const Box& b) {
  float lo, hi;
  clipPositionRange(u, b, lo, hi);
  // The kernel's offset is the position, negated with the normal when flipped.
  u.position = std::clamp(float(double(u.position) + (u.flip ? -mm : mm)), lo, hi);
}

render::ClipPlane rotateClipPlane(const ClipDragView& v, const render::ClipPlane& plane, const Box& b,
                                  double dx, double dy, double degPerPixel) {
  Mat4 modelFromWorld;
  if (!invert(v.worldFromModel, modelFromWorld)) return plane;
  // The view's axes in the volume frame (screen y runs down, camera.up runs up).
  const Vec3 up = normalize(modelFromWorld.transformVector(Vec3(v.camera.up)));
  const Vec3 right = normalize(modelFromWorld.transformVector(Vec3(v.camera.right)));
  const double k = degPerPixel * 3.14159265358979323846 / 180.0;
  const Vec3 a = clipPlaneAnchor(plane, b);
  Vec3 n = normalize(Vec3(plane.normal));
  // Dragging right swings the normal's screen tip right (about up), dragging down swings it down.
  n = rotateAbout(n, up, dx * k);
  n = rotateAbout(n, right, dy * k);
  n = normalize(n);
  render::ClipPlane r;
  r.normal = Vec3f(n);
  r.offset = float(dot(n, a));
  return r;
}

std::vector<Vec3> clipPlaneOutline(const render::ClipPlane& plane, const Box& b) {
  const Vec3 n = normalize(Vec3(plane.normal));
  const double off = double(plane.offset);
  // The plane's crossings of the box's 12 edges.
  std::vector<Vec3> pts;
  const auto corner = [&](int i) {
    return Vec3{(i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z};
  };
  for (int i = 0; i < 8; ++i)
    for (int bit = 1; bit < 8; bit <<= 1) {
      if (i & bit) continue;
      const Vec3 p = corner(i), q = corner(i | bit);
      const double dp = dot(n, p) - off, dq = dot(n, q) - off;
      if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0)) continue;
      if (dp == dq) continue;  // the edge lies in the plane: its ends come from the other edges
      const double t = std::clamp(dp / (dp - dq), 0.0, 1.0);
      pts.push_back(p + (q - p) * t);
    }
  if (pts.size() < 3) return {};
  // Order around the centroid in the plane's own axes; merge corners hit by several edges.
  Vec3 c{0, 0, 0};
  for (const Vec3& p : pts) c = c + p;
  c = c / double(pts.size());
  const Vec3 u = normalize(std::fabs(n.x) < 0.9 ? cross(n, Vec3{1, 0, 0}) : cross(n, Vec3{0, 1, 0}));
  const Vec3 w = cross(n, u);
  std::sort(pts.begin(), pts.end(), [&](const Vec3& p, const Vec3& q) {
    return std::atan2(dot(p - c, w), dot(p - c, u)) < std::atan2(dot(q - c, w), dot(q - c, u));
  });
  const double eps = 1e-6 * std::max(1.0, length(b.size()));
  std::vector<Vec3> out;
  for (const Vec3& p : pts)
    if (out.empty() || length(p - out.back()) > eps) out.push_back(p);
  if (out.size() > 1 && length(out.front() - out.back()) <= eps) out.pop_back();
  if (out.size() < 3) return {};
  return out;
}

}  // namespace ll::app
