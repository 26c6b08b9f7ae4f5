#pragma once
// Unit quaternions for rotations (model pose, palm-basis deltas). Core has vectors and 4x4
// matrices only; rotations compose and interpolate (replay sampling) better as quaternions.
#include <cmath>

#include "core/math.hpp"

namespace ll::gesture {

struct Quat {
  double w = 1, x = 0, y = 0, z = 0;

  static Quat identity() { return {}; }
  static Quat fromAxisAngle(Vec3 axis, double angle) {
    axis = normalize(axis);
    double s = std::sin(angle / 2);
    return {std::cos(angle / 2), axis.x * s, axis.y * s, axis.z * s};
  }
  // From an orthonormal basis given as the columns (images of x, y, z). Shepperd's method.
  static Quat fromBasis(Vec3 c0, Vec3 c1, Vec3 c2) {
    double m00 = c0.x, m11 = c1.y, m22 = c2.z, tr = m00 + m11 + m22;
    Quat q;
    if (tr > 0) {
      double s = std::sqrt(tr + 1) * 2;
      q = {s / 4, (c1.z - c2.y) / s, (c2.x - c0.z) / s, (c0.y - c1.x) / s};
    } else if (m00 > m11 && m00 > m22) {
      double s = std::sqrt(1 + m00 - m11 - m22) * 2;
      q = {(c1.z - c2.y) / s, s / 4, (c1.x + c0.y) / s, (c2.x + c0.z) / s};
    } else if (m11 > m22) {
      double s = std::sqrt(1 + m11 - m00 - m22) * 2;
      q = {(c2.x - c0.z) / s, (c1.x + c0.y) / s, s / 4, (c2.y + c1.z) / s};
    } else {
      double s = std::sqrt(1 + m22 - m00 - m11) * 2;
      q = {(c0.y - c1.x) / s, (c2.x + c0.z) / s, (c2.y + c1.z) / s, s / 4};
    }
    return q.normalized();
  }
  Quat normalized() const {
    double n = std::sqrt(w * w + x * x + y * y + z * z);
    return n > 0 ? Quat{w / n, x / n, y / n, z / n} : Quat{};
  }
  Quat conjugate() const { return {w, -x, -y, -z}; }
  double angle() const { return 2 * std::atan2(std::sqrt(x * x + y * y + z * z), std::fabs(w)); }
  Vec3 axis() const {
    Vec3 a{x, y, z};
    if (w < 0) a = -a;
    double l = length(a);
    return l > 1e-12 ? a / l : Vec3{1, 0, 0};
  }
  Vec3 rotate(Vec3 v) const {
    Vec3 u{x, y, z};
    Vec3 t = cross(u, v) * 2.0;
    return v + t * w + cross(u, t);
  }
  // Rotation part as a 4x4 matrix (row-major, acts on column vectors).
  Mat4 toMat4() const {
    Mat4 m = Mat4::identity();
    Vec3 c0 = rotate({1, 0, 0}), c1 = rotate({0, 1, 0}), c2 = rotate({0, 0, 1});
    for (int r = 0; r < 3; ++r) { m.m[r][0] = c0[r]; m.m[r][1] = c1[r]; m.m[r][2] = c2[r]; }
    return m;
  }
};

inline Quat operator*(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

inline Quat slerp(Quat a, Quat b, double t) {
  double d = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
  if (d < 0) { b = {-b.w, -b.x, -b.y, -b.z}; d = -d; }
  if (d > 0.9995) {
    return Quat{a.w + (b.w - a.w) * t, a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t}.normalized();
  }
  double th = std::acos(d), s = std::sin(th);
  double wa = std::sin((1 - t) * th) / s, wb = std::sin(t * th) / s;
  return Quat{wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z}.normalized();
}

}  // namespace ll::gesture
