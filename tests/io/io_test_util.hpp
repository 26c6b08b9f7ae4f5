#pragma once
// Small helpers shared by the io tests.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <string>

#include "core/volume.hpp"

namespace ll::test {

inline double maxAffineDiff(const Mat4& a, const Mat4& b) {
  double d = 0;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) d = std::max(d, std::fabs(a.m[r][c] - b.m[r][c]));
  return d;
}

inline void writeText(const std::filesystem::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}

inline void writeBytes(const std::filesystem::path& p, const void* d, std::size_t n) {
  std::ofstream f(p, std::ios::binary);
  f.write(static_cast<const char*>(d), std::streamsize(n));
}

inline std::string readAll(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// Centroid (world, RAS mm) of voxels whose real value exceeds `threshold`.
inline Vec3 centroidAbove(const Volume& v, double threshold, std::int64_t* count = nullptr) {
  Vec3 s{0, 0, 0};
  std::int64_t n = 0;
  for (std::int64_t k = 0; k < v.dims().z; ++k)
    for (std::int64_t j = 0; j < v.dims().y; ++j)
      for (std::int64_t i = 0; i < v.dims().x; ++i)
        if (v.valueAt(i, j, k) > threshold) {
          s = s + v.worldFromVoxel().transformPoint(Vec3{double(i), double(j), double(k)});
          ++n;
        }
  if (count) *count = n;
  return n ? s / double(n) : s;
}

}  // namespace ll::test
