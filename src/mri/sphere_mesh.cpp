#include "mri/sphere_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>
#include <utility>

namespace ll::mri {

SurfaceMesh icosphere(int subdivisions) {
  SurfaceMesh m;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  m.vertices = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& v : m.vertices) v = normalize(v);
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back(normalize((m.vertices[std::size_t(a)] + m.vertices[std::size_t(b)]) * 0.5));
      int id = int(m.vertices.size()) - 1;
      mid.emplace(key, id);
      return id;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(m.triangles.size() * 4);
    for (auto [a, b, c] : m.triangles) {
      int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.push_back({a, ab, ca});
      next.push_back({b, bc, ab});
      next.push_back({c, ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  // Make every triangle counter-clockwise seen from outside (normal along the position).
  for (auto& tri : m.triangles) {
    const Vec3 a = m.vertices[std::size_t(tri[0])], b = m.vertices[std::size_t(tri[1])],
               c = m.vertices[std::size_t(tri[2])];
    if (dot(cross(b - a, c - a), a + b + c) < 0) std::swap(tri[1], tri[2]);
  }
  m.neighbours.assign(m.vertices.size(), {});
  m.vertexTriangles.assign(m.vertices.size(), {});
  for (std::size_t t3 = 0; t3 < m.triangles.size(); ++t3) {
    const auto& tri = m.triangles[t3];
    for (int e = 0; e < 3; ++e) {
      auto& nb = m.neighbours[std::size_t(tri[std::size_t(e)])];
      for (int f = 1; f <= 2; ++f) {
        int o = tri[std::size_t((e + f) % 3)];
        if (std::find(nb.begin(), nb.end(), o) == nb.end()) nb.push_back(o);
      }
      m.vertexTriangles[std::size_t(tri[std::size_t(e)])].push_back(int(t3));
    }
  }
  return m;
}

// Segment [p, q] crosses triangle (a, b, c) at an interior point of both (Moller-Trumbore).
namespace {

bool segmentCrossesTriangle(Vec3 p, Vec3 q, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 d = q - p, e1 = b - a, e2 = c - a, h = cross(d, e2);
  const double det = dot(e1, h);
  if (std::fabs(det) < 1e-12) return false;
  const Vec3 s = p - a;
  const double u = dot(s, h) / det;
  if (u <= 0 || u >= 1) return false;
  const Vec3 qv = cross(s, e1);
  const double v = dot(d, qv) / det;
  if (v <= 0 || u + v >= 1) return false;
  const double t = dot(e2, qv) / det;
  return t > 0 && t < 1;
}

}  // namespace

// Self-intersection test: does any mesh edge pass through a triangle it does not belong to?
// Two closed sheets that cross always have such an edge, so this finds every fold-through and
// has no false alarms from parts of the surface that merely come close (narrow gyri, the
// brain stem beside the temporal lobes). Triangles are binned in a hash grid of about one
// edge length, and each edge is tested only against the triangles in the cells it touches.
bool selfIntersects(const SurfaceMesh& mesh) {
  double edgeSum = 0;
  std::size_t edges = 0;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    for (int o : mesh.neighbours[v]) { edgeSum += length(mesh.vertices[v] - mesh.vertices[std::size_t(o)]); ++edges; }
  const double cell = std::max(1e-6, 2.0 * edgeSum / double(std::max<std::size_t>(1, edges)));
  auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return ((x & 0x1fffff) << 42) | ((y & 0x1fffff) << 21) | (z & 0x1fffff);
  };
  auto cellOf = [&](double x) { return std::int64_t(std::floor(x / cell)); };
  std::unordered_map<std::int64_t, std::vector<int>> hash;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tr = mesh.triangles[t];
    Vec3 lo = mesh.vertices[std::size_t(tr[0])], hi = lo;
    for (int c = 1; c < 3; ++c) {
      const Vec3 v = mesh.vertices[std::size_t(tr[std::size_t(c)])];
      lo = Vec3(std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.z, v.z));
      hi = Vec3(std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.z, v.z));
    }
    for (auto z = cellOf(lo.z); z <= cellOf(hi.z); ++z)
      for (auto y = cellOf(lo.y); y <= cellOf(hi.y); ++y)
        for (auto x = cellOf(lo.x); x <= cellOf(hi.x); ++x) hash[key(x, y, z)].push_back(int(t));
  }
  std::vector<int> seen(mesh.triangles.size(), -1);
  int edgeId = 0;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    for (int o : mesh.neighbours[v]) {
      if (std::size_t(o) < v) continue;
      ++edgeId;
      const Vec3 p = mesh.vertices[v], q = mesh.vertices[std::size_t(o)];
      const Vec3 lo(std::min(p.x, q.x), std::min(p.y, q.y), std::min(p.z, q.z));
      const Vec3 hi(std::max(p.x, q.x), std::max(p.y, q.y), std::max(p.z, q.z));
      for (auto z = cellOf(lo.z); z <= cellOf(hi.z); ++z)
        for (auto y = cellOf(lo.y); y <= cellOf(hi.y); ++y)
          for (auto x = cellOf(lo.x); x <= cellOf(hi.x); ++x) {
            auto it = hash.find(key(x, y, z));
            if (it == hash.end()) continue;
            for (int t : it->second) {
              if (seen[std::size_t(t)] == edgeId) continue;
              seen[std::size_t(t)] = edgeId;
              const auto& tr = mesh.triangles[std::size_t(t)];
              bool shares = false;
              for (int c : tr) shares = shares || c == int(v) || c == o;
              if (shares) continue;
              if (segmentCrossesTriangle(p, q, mesh.vertices[std::size_t(tr[0])], mesh.vertices[std::size_t(tr[1])],
                                         mesh.vertices[std::size_t(tr[2])])) {
                return true;
              }
            }
          }
    }
  return false;
}

MaskGrid voxelise(const SurfaceMesh& mesh, Dims dims, Vec3 sp) {
  MaskGrid mask(dims, sp);
  // Crossings of each (j,k) row with the surface. The rays are nudged off the lattice by a
  // tiny irrational offset so that they never pass exactly through a vertex or an edge.
  const double ey = 1.234567e-4 * sp.y, ez = 2.345678e-4 * sp.z;
  std::vector<std::vector<float>> rows(std::size_t(dims.y * dims.z));
  for (const auto& tri : mesh.triangles) {
    const Vec3 a = mesh.vertices[std::size_t(tri[0])], b = mesh.vertices[std::size_t(tri[1])],
               c = mesh.vertices[std::size_t(tri[2])];
    double ylo = std::min({a.y, b.y, c.y}), yhi = std::max({a.y, b.y, c.y});
    double zlo = std::min({a.z, b.z, c.z}), zhi = std::max({a.z, b.z, c.z});
    auto j0 = std::max<std::int64_t>(0, std::int64_t(std::ceil((ylo - ey) / sp.y)));
    auto j1 = std::min<std::int64_t>(dims.y - 1, std::int64_t(std::floor((yhi - ey) / sp.y)));
    auto k0 = std::max<std::int64_t>(0, std::int64_t(std::ceil((zlo - ez) / sp.z)));
    auto k1 = std::min<std::int64_t>(dims.z - 1, std::int64_t(std::floor((zhi - ez) / sp.z)));
    const double det = (b.y - a.y) * (c.z - a.z) - (c.y - a.y) * (b.z - a.z);
    if (det == 0) continue;
    for (auto k = k0; k <= k1; ++k)
      for (auto j = j0; j <= j1; ++j) {
        double py = double(j) * sp.y + ey, pz = double(k) * sp.z + ez;
        double u = ((py - a.y) * (c.z - a.z) - (c.y - a.y) * (pz - a.z)) / det;
        double v = ((b.y - a.y) * (pz - a.z) - (py - a.y) * (b.z - a.z)) / det;
        if (u < 0 || v < 0 || u + v > 1) continue;
        double x = a.x + u * (b.x - a.x) + v * (c.x - a.x);
        rows[std::size_t(k * dims.y + j)].push_back(float(x));
      }
  }
  for (std::int64_t k = 0; k < dims.z; ++k)
    for (std::int64_t j = 0; j < dims.y; ++j) {
      auto& xs = rows[std::size_t(k * dims.y + j)];
      if (xs.size() < 2) continue;
      std::sort(xs.begin(), xs.end());
      for (std::size_t p = 0; p + 1 < xs.size(); p += 2) {
        auto i0 = std::max<std::int64_t>(0, std::int64_t(std::ceil(xs[p] / sp.x)));
        auto i1 = std::min<std::int64_t>(dims.x - 1, std::int64_t(std::floor(xs[p + 1] / sp.x)));
        for (auto i = i0; i <= i1; ++i) mask(i, j, k) = 1;
      }
    }
  return mask;
}

}  // namespace ll::mri
