#include "app/viewer/core/view_pose.hpp"

#include <algorithm>
#include <cmath>

namespace ll::app {

render::Camera anteriorCamera(const Vec3& centre, double radius, int width, int height, double zoom,
                              render::Projection projection) {
  render::Camera c;
  c.projection = projection;
  c.width = std::max(1, width);
  c.height = std::max(1, height);
  c.forward = Vec3f(0, -1, 0);  // looking posterior
  c.up = Vec3f(0, 0, 1);        // superior
  c.right = cross(c.forward, c.up);
  zoom = std::max(zoom, 1e-3);
  double halfFov = std::atan(double(c.tanHalfFovY));
  // Distance at which the sphere fits the shorter image side.
  double aspect = std::min(1.0, double(c.width) / double(c.height));
  double dist = radius / std::sin(halfFov) / aspect / zoom;
  c.position = Vec3f(centre - Vec3(c.forward) * dist);
  c.orthoHalfHeight = float(radius / aspect / zoom);
  if (projection == render::Projection::Orthographic) c.position = Vec3f(centre - Vec3(c.forward) * (radius * 2));
  return c;
}

Mat4 worldFromModel(const ViewPose& pose, const Vec3& centre) {
  return Mat4::translation(centre + pose.shift) * pose.rotation * Mat4::translation(-centre);
}

Mat4 axisAngle(const Vec3& axisIn, double a) {
  Vec3 u = normalize(axisIn);
  double c = std::cos(a), s = std::sin(a), t = 1 - c;
  Mat4 r = Mat4::identity();
  r.m[0][0] = c + u.x * u.x * t;
  r.m[0][1] = u.x * u.y * t - u.z * s;
  r.m[0][2] = u.x * u.z * t + u.y * s;
  r.m[1][0] = u.y * u.x * t + u.z * s;
  r.m[1][1] = c + u.y * u.y * t;
  r.m[1][2] = u.y * u.z * t - u.x * s;
  r.m[2][0] = u.z * u.x * t - u.y * s;
  r.m[2][1] = u.z * u.y * t + u.x * s;
  r.m[2][2] = c + u.z * u.z * t;
  return r;
}

Mat4 trackballRotation(const render::Camera& cam, double dx, double dy, double height) {
  double len = std::sqrt(dx * dx + dy * dy);
  if (len <= 0 || height <= 0) return Mat4::identity();
  // Screen drag d = dx*right - dy*up; the surface under the cursor follows it when the model
  // turns about axis = d x forward, by an angle proportional to |d|.
  Vec3 right(cam.right), up(cam.up), fwd(cam.forward);
  Vec3 d = right * dx - up * dy;
  Vec3 axis = cross(d, fwd);  // d = right gives axis = up: the front moves right
  return axisAngle(axis, 3.14159265358979 * len / height);
}

}  // namespace ll::app
