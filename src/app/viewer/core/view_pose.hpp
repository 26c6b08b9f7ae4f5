#pragma once
// The viewer's mouse-driven view until/unless app/controller provides it: a model rotation about
// the volume centre, a shift and a zoom, and the fixed anterior camera they are seen from.
#include "core/math.hpp"
#include "render/kernel/render_params.hpp"

namespace ll::app {

struct ViewPose {
  Mat4 rotation = Mat4::identity();  // world-frame rotation of the model about its centre
  Vec3 shift{0, 0, 0};               // world mm
  double zoom = 1.0;
};

// Camera in front of the face (anterior, +y in RAS), up = superior, framing a sphere of `radius`
// mm around `centre` at zoom 1.
render::Camera anteriorCamera(const Vec3& centre, double radius, int width, int height, double zoom,
                              render::Projection projection);

// worldFromModel = T(centre + shift) * rotation * T(-centre).
Mat4 worldFromModel(const ViewPose& pose, const Vec3& centre);

// Trackball: a drag of (dx, dy) pixels in a view `height` pixels high turns the model about the
// view axis perpendicular to the drag (camera frame right/up), 180 degrees per view height.
Mat4 trackballRotation(const render::Camera& cam, double dx, double dy, double height);

// Rotation matrix about a unit axis.
Mat4 axisAngle(const Vec3& axis, double radians);

}  // namespace ll::app
