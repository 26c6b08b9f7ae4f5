#include "mri/morphology.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace ll::mri {
namespace {

// Flood fill over voxels where pass(n) holds, from the given seeds, 6-connected.
template <class Pass>
std::vector<std::uint8_t> flood(const Dims& d, std::vector<std::int64_t> stack, Pass pass) {
  std::vector<std::uint8_t> seen(std::size_t(d.count()), 0);
  for (auto s : stack) seen[std::size_t(s)] = 1;
  const std::int64_t sx = 1, sy = d.x, sz = d.x * d.y;
  while (!stack.empty()) {
    std::int64_t n = stack.back();
    stack.pop_back();
    std::int64_t i = n % d.x, j = (n / d.x) % d.y, k = n / sz;
    auto visit = [&](std::int64_t m) {
      if (!seen[std::size_t(m)] && pass(m)) { seen[std::size_t(m)] = 1; stack.push_back(m); }
    };
    if (i > 0) visit(n - sx);
    if (i + 1 < d.x) visit(n + sx);
    if (j > 0) visit(n - sy);
    if (j + 1 < d.y) visit(n + sy);
    if (k > 0) visit(n - sz);
    if (k + 1 < d.z) visit(n + sz);
  }
  return seen;
}

// 1-D squared-distance transform of f (squared distances in units of `w`^2 per index step).
void dt1d(const float* f, std::int64_t n, double w2, float* out, std::vector<int>& v, std::vector<double>& z) {
  v.resize(std::size_t(n));
  z.resize(std::size_t(n) + 1);
  const double inf = std::numeric_limits<double>::infinity();
  int k = -1;
  for (std::int64_t q = 0; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;
    double s = 0;
    while (k >= 0) {
      int p = v[std::size_t(k)];
      s = ((f[q] + w2 * double(q) * double(q)) - (f[p] + w2 * double(p) * double(p))) / (2.0 * w2 * double(q - p));
      if (s <= z[std::size_t(k)]) --k; else break;
    }
    ++k;
    v[std::size_t(k)] = int(q);
    z[std::size_t(k)] = k == 0 ? -inf : s;
    z[std::size_t(k) + 1] = inf;
  }
  if (k < 0) {
    for (std::int64_t q = 0; q < n; ++q) out[q] = std::numeric_limits<float>::infinity();
    return;
  }
  int j = 0;
  for (std::int64_t q = 0; q < n; ++q) {
    while (z[std::size_t(j) + 1] < double(q)) ++j;
    double dq = double(q - v[std::size_t(j)]);
    out[q] = float(w2 * dq * dq + f[v[std::size_t(j)]]);
  }
}

}  // namespace

MaskGrid fillHoles(const MaskGrid& m) {
  const Dims d = m.dims;
  std::vector<std::int64_t> seeds;
  for (std::int64_t k = 0; k < d.z; ++k)
    for (std::int64_t j = 0; j < d.y; ++j)
      for (std::int64_t i = 0; i < d.x; ++i) {
        bool border = i == 0 || j == 0 || k == 0 || i == d.x - 1 || j == d.y - 1 || k == d.z - 1;
        if (border && !m(i, j, k)) seeds.push_back(m.index(i, j, k));
      }
  auto outside = flood(d, std::move(seeds), [&](std::int64_t n) { return m[n] == 0; });
  MaskGrid r = MaskGrid::like(m);
  for (std::int64_t n = 0; n < m.size(); ++n) r[n] = outside[std::size_t(n)] ? 0 : 1;
  return r;
}

MaskGrid largestComponent(const MaskGrid& m) {
  std::vector<std::int32_t> label(std::size_t(m.size()), 0);
  std::int32_t best = 0, next = 0;
  std::int64_t bestSize = 0;
  const Dims d = m.dims;
  std::vector<std::int64_t> stack;
  for (std::int64_t s = 0; s < m.size(); ++s) {
    if (!m[s] || label[std::size_t(s)]) continue;
    ++next;
    std::int64_t size = 0;
    stack.assign(1, s);
    label[std::size_t(s)] = next;
    while (!stack.empty()) {
      std::int64_t n = stack.back();
      stack.pop_back();
      ++size;
      std::int64_t i = n % d.x, j = (n / d.x) % d.y, k = n / (d.x * d.y);
      auto visit = [&](std::int64_t q) {
        if (m[q] && !label[std::size_t(q)]) { label[std::size_t(q)] = next; stack.push_back(q); }
      };
      if (i > 0) visit(n - 1);
      if (i + 1 < d.x) visit(n + 1);
      if (j > 0) visit(n - d.x);
      if (j + 1 < d.y) visit(n + d.x);
      if (k > 0) visit(n - d.x * d.y);
      if (k + 1 < d.z) visit(n + d.x * d.y);
    }
    if (size > bestSize) { bestSize = size; best = next; }
  }
  MaskGrid r = MaskGrid::like(m);
  for (std::int64_t n = 0; n < m.size(); ++n) r[n] = (best && label[std::size_t(n)] == best) ? 1 : 0;
  return r;
}

FloatGrid distanceSquaredMm(const MaskGrid& feature) {
  const Dims d = feature.dims;
  FloatGrid g = FloatGrid::like(feature, std::numeric_limits<float>::infinity());
  for (std::int64_t n = 0; n < g.size(); ++n)
    if (feature[n]) g[n] = 0.f;
  std::vector<float> in, out;
  std::vector<int> v;
  std::vector<double> z;
  auto pass = [&](int axis) {
    const std::int64_t len = d[axis];
    const std::int64_t stride = axis == 0 ? 1 : (axis == 1 ? d.x : d.x * d.y);
    const double w2 = feature.spacing[axis] * feature.spacing[axis];
    in.resize(std::size_t(len));
    out.resize(std::size_t(len));
    for (std::int64_t k = 0; k < d.z; ++k)
      for (std::int64_t j = 0; j < d.y; ++j)
        for (std::int64_t i = 0; i < d.x; ++i) {
          // visit each line once: at its first element along `axis`
          std::int64_t c = axis == 0 ? i : (axis == 1 ? j : k);
          if (c != 0) continue;
          std::int64_t base = g.index(i, j, k);
          for (std::int64_t q = 0; q < len; ++q) in[std::size_t(q)] = g[base + q * stride];
          dt1d(in.data(), len, w2, out.data(), v, z);
          for (std::int64_t q = 0; q < len; ++q) g[base + q * stride] = out[std::size_t(q)];
        }
  };
  pass(0);
  pass(1);
  pass(2);
  return g;
}

MaskGrid boundary(const MaskGrid& m) {
  MaskGrid b = MaskGrid::like(m);
  const Dims d = m.dims;
  for (std::int64_t k = 0; k < d.z; ++k)
    for (std::int64_t j = 0; j < d.y; ++j)
      for (std::int64_t i = 0; i < d.x; ++i) {
        if (!m(i, j, k)) continue;
        bool edge = i == 0 || j == 0 || k == 0 || i == d.x - 1 || j == d.y - 1 || k == d.z - 1 || !m(i - 1, j, k) ||
                    !m(i + 1, j, k) || !m(i, j - 1, k) || !m(i, j + 1, k) || !m(i, j, k - 1) || !m(i, j, k + 1);
        b(i, j, k) = edge ? 1 : 0;
      }
  return b;
}

MaskGrid dilateMm(const MaskGrid& m, double r) {
  FloatGrid d2 = distanceSquaredMm(m);
  MaskGrid o = MaskGrid::like(m);
  const float r2 = float(r * r);
  for (std::int64_t n = 0; n < m.size(); ++n) o[n] = d2[n] <= r2 ? 1 : 0;
  return o;
}

MaskGrid erodeMm(const MaskGrid& m, double r) {
  MaskGrid inv = MaskGrid::like(m);
  for (std::int64_t n = 0; n < m.size(); ++n) inv[n] = m[n] ? 0 : 1;
  FloatGrid d2 = distanceSquaredMm(inv);
  MaskGrid o = MaskGrid::like(m);
  const float r2 = float(r * r);
  for (std::int64_t n = 0; n < m.size(); ++n) o[n] = (m[n] && d2[n] > r2) ? 1 : 0;
  return o;
}

}  // namespace ll::mri
