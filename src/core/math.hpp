#pragma once
// Small vector/matrix math, host-device safe (no exceptions, no allocation).
#include <cmath>

#include "core/hd.hpp"

namespace ll {

template <class T>
struct Vec3T {
  T x{}, y{}, z{};
  LL_HD constexpr Vec3T() = default;
  LL_HD constexpr Vec3T(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}
  template <class U>
  LL_HD constexpr explicit Vec3T(const Vec3T<U>& o) : x(T(o.x)), y(T(o.y)), z(T(o.z)) {}
  LL_HD constexpr T operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  LL_HD constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};
using Vec3 = Vec3T<double>;
using Vec3f = Vec3T<float>;

template <class T> LL_HD_INLINE constexpr Vec3T<T> operator+(Vec3T<T> a, Vec3T<T> b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T> LL_HD_INLINE constexpr Vec3T<T> operator-(Vec3T<T> a, Vec3T<T> b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T> LL_HD_INLINE constexpr Vec3T<T> operator-(Vec3T<T> a) { return {-a.x, -a.y, -a.z}; }
template <class T> LL_HD_INLINE constexpr Vec3T<T> operator*(Vec3T<T> a, T s) { return {a.x * s, a.y * s, a.z * s}; }
template <class T> LL_HD_INLINE constexpr Vec3T<T> operator*(T s, Vec3T<T> a) { return {a.x * s, a.y * s, a.z * s}; }
template <class T> LL_HD_INLINE constexpr Vec3T<T> operator/(Vec3T<T> a, T s) { return {a.x / s, a.y / s, a.z / s}; }
template <class T> LL_HD_INLINE constexpr Vec3T<T> mul(Vec3T<T> a, Vec3T<T> b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
template <class T> LL_HD_INLINE constexpr T dot(Vec3T<T> a, Vec3T<T> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T> LL_HD_INLINE constexpr Vec3T<T> cross(Vec3T<T> a, Vec3T<T> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T> LL_HD_INLINE T length(Vec3T<T> a) { return std::sqrt(dot(a, a)); }
template <class T> LL_HD_INLINE Vec3T<T> normalize(Vec3T<T> a) {
  T l = length(a);
  return l > T(0) ? a / l : Vec3T<T>{};
}
template <class T> LL_HD_INLINE constexpr Vec3T<T> vmin(Vec3T<T> a, Vec3T<T> b) {
  return {a.x < b.x ? a.x : b.x, a.y < b.y ? a.y : b.y, a.z < b.z ? a.z : b.z};
}
template <class T> LL_HD_INLINE constexpr Vec3T<T> vmax(Vec3T<T> a, Vec3T<T> b) {
  return {a.x > b.x ? a.x : b.x, a.y > b.y ? a.y : b.y, a.z > b.z ? a.z : b.z};
}

// 4x4 matrix, row-major: m[r][c]. Affine transforms act on column vectors: y = M x.
template <class T>
struct Mat4T {
  T m[4][4]{};
  LL_HD static constexpr Mat4T identity() {
    Mat4T r;
    for (int i = 0; i < 4; ++i) r.m[i][i] = T(1);
    return r;
  }
  LL_HD static constexpr Mat4T scale(Vec3T<T> s) {
    Mat4T r = identity();
    r.m[0][0] = s.x; r.m[1][1] = s.y; r.m[2][2] = s.z;
    return r;
  }
  LL_HD static constexpr Mat4T translation(Vec3T<T> t) {
    Mat4T r = identity();
    r.m[0][3] = t.x; r.m[1][3] = t.y; r.m[2][3] = t.z;
    return r;
  }
  template <class U>
  LL_HD constexpr explicit Mat4T(const Mat4T<U>& o) {
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m[r][c] = T(o.m[r][c]);
  }
  LL_HD constexpr Mat4T() = default;
  LL_HD constexpr Vec3T<T> transformPoint(Vec3T<T> p) const {
    return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
            m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]};
  }
  LL_HD constexpr Vec3T<T> transformVector(Vec3T<T> v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  LL_HD constexpr Vec3T<T> column(int c) const { return {m[0][c], m[1][c], m[2][c]}; }
};
using Mat4 = Mat4T<double>;
using Mat4f = Mat4T<float>;

template <class T>
LL_HD_INLINE constexpr Mat4T<T> operator*(const Mat4T<T>& a, const Mat4T<T>& b) {
  Mat4T<T> r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      T s = 0;
      for (int k = 0; k < 4; ++k) s += a.m[i][k] * b.m[k][j];
      r.m[i][j] = s;
    }
  return r;
}

// General 4x4 inverse (Gauss-Jordan with partial pivoting). Returns false if singular.
template <class T>
LL_HD inline bool invert(const Mat4T<T>& in, Mat4T<T>& out) {
  T a[4][8];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      a[r][c] = in.m[r][c];
      a[r][c + 4] = (r == c) ? T(1) : T(0);
    }
  for (int c = 0; c < 4; ++c) {
    int piv = c;
    T best = std::fabs(a[c][c]);
    for (int r = c + 1; r < 4; ++r)
      if (std::fabs(a[r][c]) > best) { best = std::fabs(a[r][c]); piv = r; }
    if (!(best > T(0))) return false;  // singular or NaN
    if (piv != c)
      for (int k = 0; k < 8; ++k) { T t = a[c][k]; a[c][k] = a[piv][k]; a[piv][k] = t; }
    T inv = T(1) / a[c][c];
    for (int k = 0; k < 8; ++k) a[c][k] *= inv;
    for (int r = 0; r < 4; ++r) {
      if (r == c) continue;
      T f = a[r][c];
      if (f == T(0)) continue;
      for (int k = 0; k < 8; ++k) a[r][k] -= f * a[c][k];
    }
  }
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out.m[r][c] = a[r][c + 4];
  return true;
}

template <class T>
struct BoxT {
  Vec3T<T> lo{}, hi{};
  LL_HD constexpr Vec3T<T> size() const { return hi - lo; }
  LL_HD constexpr Vec3T<T> center() const { return (lo + hi) * T(0.5); }
};
using Box = BoxT<double>;
using Boxf = BoxT<float>;

LL_HD_INLINE constexpr float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

}  // namespace ll
