#include "mri/sphere_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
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
