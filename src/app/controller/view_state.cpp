#include "app/controller/view_state.hpp"

#include <cmath>

namespace ll::app {
namespace {
constexpr double kDeg = M_PI / 180;

struct Axes {
  Vec3 x, y, z;  // view axes in world coordinates
};

Axes viewAxes(const CameraState& cam) {
  double az = cam.azimuthDeg * kDeg, el = std::fmax(-89.0, std::fmin(89.0, cam.elevationDeg)) * kDeg;
  // Eye direction from the target: anterior (+y) turned by azimuth about +z, raised by elevation.
  Vec3 z{-std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el)};
  Vec3 x = normalize(cross(Vec3{0, 0, 1}, z));
  Vec3 y = cross(z, x);
  return {x, y, z};
}
}  // namespace

Quat viewFromWorldRotation(const CameraState& cam) {
  Axes a = viewAxes(cam);
  // Rows of viewFromWorld are the view axes; as columns of the inverse they form worldFromView.
  return Quat::fromBasis(a.x, a.y, a.z).conjugate();
}

CameraPose cameraPose(const CameraState& cam, const Box& b) {
  Axes a = viewAxes(cam);
  Vec3 centre = b.center();
  double radius = 0.5 * length(b.size());
  double fov = cam.fovYDeg * kDeg;
  double dist = radius / std::sin(fov / 2) / (cam.zoom > 1e-6 ? cam.zoom : 1e-6);
  CameraPose p;
  p.target = centre - a.x * cam.panX - a.y * cam.panY;  // panning right moves the scene right
  p.eye = p.target + a.z * dist;
  p.up = a.y;
  p.fovYDeg = cam.fovYDeg;
  Mat4 m = Mat4::identity();
  Vec3 rows[3] = {a.x, a.y, a.z};
  for (int r = 0; r < 3; ++r) {
    m.m[r][0] = rows[r].x;
    m.m[r][1] = rows[r].y;
    m.m[r][2] = rows[r].z;
    m.m[r][3] = -dot(rows[r], p.eye);
  }
  p.viewFromWorld = m;
  return p;
}

Mat4 worldFromVolume(const ModelPose& pose, const Vec3& c) {
  return Mat4::translation(c + pose.translation) * pose.rotation.toMat4() * Mat4::translation(-c);
}

}  // namespace ll::app
