#pragma once
// Small helpers shared by the io tests.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "core/volume.hpp"
#include "support/test_data.hpp"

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

// Runs f, which must throw an ll::InputError naming `field`; returns its message for further checks
// (empty, with a test failure, when f does not throw or names another field).
template <class F>
std::string inputErrorOf(F&& f, const std::string& field) {
  try {
    f();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError naming '" << field << "'";
  return {};
}

// A fresh folder holding two DICOM series (links to the first three slices of the GE tilted series
// and to pydicom's CT_small); empty when the shared data is missing, so the caller can skip.
inline std::filesystem::path twoSeriesFolder() {
  namespace fs = std::filesystem;
  const fs::path ge = dataPath("dicom/ct_head_ge_gantry_tilt");
  const fs::path single = dataPath("dicom/pydicom_single_slices/CT_small.dcm");
  if (!fs::exists(ge) || !fs::exists(single)) return {};
  const fs::path dir = scratchDir() / "two";
  fs::create_directories(dir);
  for (int i = 1; i <= 3; ++i) {
    char n[16];
    std::snprintf(n, sizeof n, "%02d.dcm", i);
    fs::create_symlink(ge / n, dir / n);
  }
  fs::create_symlink(single, dir / "ct_small.dcm");
  return dir;
}

}  // namespace ll::test
