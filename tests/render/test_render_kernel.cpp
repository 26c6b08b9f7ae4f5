// The kernel on analytic cases: compositing, cameras, skipping queries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "phantoms.hpp"
#include "render/common/skip_flags.hpp"
#include "render/common/step_tables.hpp"
#include "render/kernel/camera_setup.hpp"
#include "render/kernel/classifier.hpp"
#include "render/kernel/march.hpp"
#include "render/kernel/sampler.hpp"
#include "transfer/baked_tf.hpp"

namespace ll::render {
namespace {

// An orthographic camera looking down -z at the box [0,n-1]^2, image covering it exactly.
Camera topOrtho(int n, int px) {
  Camera c;
  c.projection = Projection::Orthographic;
  c.position = Vec3f{0.5f * float(n - 1), 0.5f * float(n - 1), float(n) + 10.f};
  c.forward = {0, 0, -1};
  c.up = {0, 1, 0};
  c.right = {1, 0, 0};
  c.orthoHalfHeight = 0.5f * float(n - 1);
  c.width = c.height = px;
  return c;
}

TEST(RenderKernel, ConstantVolumeCompositesAnalytically) {
  // Constant value and TF: n samples of opacity a' = 1 - (1 - A)^(step/unit) composite to
  // 1 - (1 - a')^n, and the colour to (1 - (1 - a')^n) * C.
  const int n = 16;
  auto vol = test::constantVolume(n, 100);
  TransferFunction tf = test::oneBand(0, 0, 255, 255, 1.f, 0.5f, 0.25f, 0.1f);
  BakedTf baked(tf, 0.f, 255.f);
  RenderSettings s;
  s.shading = false;
  s.jitter = false;
  s.stepVoxels = 0.4f;  // 15 / 0.4 = 37.5: 38 samples, no sample on the exit face
  s.earlyTermination = 1.f;
  s.background = Rgbaf{0, 0, 0, 0};
  VolumeGeometry g{Mat4::identity(), n, n, n};
  FrameParams f = makeFrameParams(topOrtho(n, 8), Mat4::identity(), g, s, 255.f, 1.f);
  EXPECT_FLOAT_EQ(f.opacityExponent, 0.4f);
  StepTables st(baked.view(), f.opacityExponent);
  TfClassifier cls{st.view(), st.range(), nullptr};
  TrilinearSampler<std::uint8_t> sampler{vol->dataAs<std::uint8_t>(), GridShape{n, n, n}, 1.f, 0.f, {}};
  SkipGridView noGrid;
  RayResult r;
  Rgbaf c = renderPixel(f, sampler, cls, noGrid, 3, 4, &r);
  ASSERT_EQ(r.samples, 38u);
  const double a1 = 1.0 - std::pow(1.0 - 0.1, 0.4);
  const double expect = 1.0 - std::pow(1.0 - a1, 38.0);
  EXPECT_NEAR(c.a, expect, 1e-5);
  EXPECT_NEAR(c.r, expect * 1.0, 1e-5);
  EXPECT_NEAR(c.g, expect * 0.5, 1e-5);
  EXPECT_NEAR(c.b, expect * 0.25, 1e-5);
  // Opacity unit of 2 voxels: half the exponent.
  s.opacityUnitVoxels = 2.f;
  EXPECT_FLOAT_EQ(makeFrameParams(topOrtho(n, 8), Mat4::identity(), g, s, 255.f, 1.f).opacityExponent, 0.2f);
}

TEST(RenderKernel, EarlyTerminationStopsAtThreshold) {
  const int n = 16;
  auto vol = test::constantVolume(n, 100);
  BakedTf baked(test::oneBand(0, 0, 255, 255, 1, 1, 1, 0.5f), 0.f, 255.f);
  RenderSettings s;
  s.shading = false;
  s.jitter = false;
  s.stepVoxels = 0.4f;
  VolumeGeometry g{Mat4::identity(), n, n, n};
  FrameParams f = makeFrameParams(topOrtho(n, 8), Mat4::identity(), g, s, 255.f, 1.f);
  StepTables st(baked.view(), f.opacityExponent);
  TfClassifier cls{st.view(), st.range(), nullptr};
  TrilinearSampler<std::uint8_t> sampler{vol->dataAs<std::uint8_t>(), GridShape{n, n, n}, 1.f, 0.f, {}};
  RayResult r;
  renderPixel(f, sampler, cls, SkipGridView{}, 1, 1, &r);
  // a' = 1 - 0.5^0.4 = 0.2421; 1 - 0.7579^k >= 0.99 first at k = 17.
  EXPECT_EQ(r.samples, 17u);
  EXPECT_GE(r.color.a, 0.99f);
}

// The fine blocks' one-label bit (the ray packets' label-aware shortcut): a range has one label
// only when every value in it takes the same first matching band, gaps and overlaps included.
TEST(RenderKernel, OneLabelRangesFollowTheFirstMatchingBand) {
  LabelBandsView b;
  b.lo[0] = 1.f, b.hi[0] = 1892.f;     // CSF
  b.lo[1] = 1900.f, b.hi[1] = 3013.f;  // GM
  b.lo[2] = 3020.f, b.hi[2] = 4095.f;  // WM
  b.lo[3] = 2500.f, b.hi[3] = 5000.f;  // overlaps GM and WM: only its own part above 4095 is label 4
  b.count = 4;
  for (bool exact : {true, false}) {
    EXPECT_TRUE(oneLabelOver(b, 0.f, 0.f, exact));          // background
    EXPECT_FALSE(oneLabelOver(b, 0.f, 1.f, exact));         // background and CSF
    EXPECT_TRUE(oneLabelOver(b, 2.f, 1890.f, exact));       // all CSF
    EXPECT_TRUE(oneLabelOver(b, 1893.f, 1899.f, exact));    // inside the CSF|GM gap: label 0 throughout
    EXPECT_FALSE(oneLabelOver(b, 1890.f, 1895.f, exact));   // CSF and the gap
    EXPECT_FALSE(oneLabelOver(b, 1890.f, 1950.f, exact));   // CSF, gap, GM
    EXPECT_TRUE(oneLabelOver(b, 2600.f, 3000.f, exact));    // GM (band 4 also holds it, but GM comes first)
    EXPECT_FALSE(oneLabelOver(b, 4000.f, 4100.f, exact));   // WM, then band 4
    EXPECT_TRUE(oneLabelOver(b, 4100.f, 4900.f, exact));    // band 4 alone
    EXPECT_FALSE(oneLabelOver(b, 3000.f, 3020.f, exact));   // GM, gap, WM
  }
  // At a band's very end: exact values are inside it; rescaled ones keep a margin (no shortcut).
  EXPECT_TRUE(oneLabelOver(b, 1.f, 1892.f, true));
  EXPECT_FALSE(oneLabelOver(b, 1.f, 1892.f, false));
  b.count = 0;
  EXPECT_TRUE(oneLabelOver(b, -1000.f, 1000.f, false));  // no bands: label 0 everywhere
}

// The pre-integrated frames' neighbourhood ranges: each block's range widened by its 26
// neighbours' (a block's face, edge and corner neighbours count; two blocks away does not).
// The empty cubes of the fine flags (bits 5-7) against a brute-force search, on random grids
// of several shapes and densities, with the other bits left as they were.
TEST(RenderKernel, EmptyRadiiAreTheLargestEmptyCubes) {
  std::uint32_t seed = 12345u;
  auto rnd = [&] { return (seed = seed * 1664525u + 1013904223u) >> 8; };
  const int dims[][3] = {{1, 1, 1}, {5, 3, 2}, {19, 23, 17}, {40, 6, 31}};
  for (const auto& d : dims) {
    for (int density : {0, 2, 20, 200}) {  // non-empty blocks per thousand
      const int X = d[0], Y = d[1], Z = d[2];
      std::vector<std::uint8_t> f(std::size_t(X) * Y * Z);
      for (auto& v : f) v = std::uint8_t((rnd() & 0xFE) | (int(rnd() % 1000) < density ? 1 : 0));
      const std::vector<std::uint8_t> before = f;
      markEmptyRadii(f.data(), X, Y, Z);
      auto emptyAt = [&](int x, int y, int z) {
        if (x < 0 || y < 0 || z < 0 || x >= X || y >= Y || z >= Z) return true;  // (the outside)
        return (before[(std::size_t(z) * Y + y) * X + x] & 1) == 0;
      };
      for (int z = 0; z < Z; ++z)
        for (int y = 0; y < Y; ++y)
          for (int x = 0; x < X; ++x) {
            int want = 0;  // the largest r whose cube is all empty
            if (emptyAt(x, y, z)) {
              for (int r = 1; r <= kFineRadiusMax; ++r) {
                bool all = true;
                for (int c = -r; c <= r && all; ++c)
                  for (int b = -r; b <= r && all; ++b)
                    for (int a = -r; a <= r && all; ++a) all = emptyAt(x + a, y + b, z + c);
                if (!all) break;
                want = r;
              }
            }
            const std::size_t i = (std::size_t(z) * Y + y) * X + x;
            ASSERT_EQ(f[i] >> kFineRadiusShift, want) << X << "x" << Y << "x" << Z << " at " << x << "," << y << "," << z;
            ASSERT_EQ(f[i] & 31, before[i] & 31);
          }
    }
  }
}

// What pre-integrated frames read from the cubes: radius >= 1 exactly where the union of the
// ranges of the block and its 26 neighbours (in the grid) has zero opacity. Fine blocks of 2
// voxels over a random volume, their ranges over the 3^3 voxels each reads, as the build makes
// them (neighbours share voxels, so their ranges overlap).
TEST(RenderKernel, RadiusOneMeansAnEmptyNeighbourhood) {
  BakedTf baked(test::oneBand(100, 110, 120, 130, 1, 1, 1, 1), 0.f, 255.f, BakeOptions{256});
  auto prefix = opacityPrefix(baked.view().entries, 256);
  const OpacityRangeView q{prefix.data(), 256, 0.f, 255.f};
  std::uint32_t seed = 777u;
  auto rnd = [&] { return (seed = seed * 1664525u + 1013904223u) >> 8; };
  const int X = 14, Y = 11, Z = 9, nx = 2 * X + 1, ny = 2 * Y + 1, nz = 2 * Z + 1;
  for (int density : {3, 10, 30}) {  // voxels per thousand in or above the band
    std::vector<float> v(std::size_t(nx) * ny * nz);
    for (auto& x : v) x = int(rnd() % 1000) < density ? float(105 + rnd() % 100) : float(rnd() % 90);
    std::vector<BrickRange> ranges(std::size_t(X) * Y * Z);
    std::vector<std::uint8_t> f(ranges.size());
    for (int z = 0; z < Z; ++z)
      for (int y = 0; y < Y; ++y)
        for (int x = 0; x < X; ++x) {
          BrickRange r{1e9f, -1e9f};
          for (int c = 0; c <= 2; ++c)
            for (int b = 0; b <= 2; ++b)
              for (int a = 0; a <= 2; ++a) {
                const float s = v[(std::size_t(2 * z + c) * ny + std::size_t(2 * y + b)) * nx + std::size_t(2 * x + a)];
                r.lo = std::min(r.lo, s);
                r.hi = std::max(r.hi, s);
              }
          const std::size_t i = (std::size_t(z) * Y + y) * X + x;
          ranges[i] = r;
          f[i] = q.any(r.lo, r.hi) ? 1 : 0;
        }
    markEmptyRadii(f.data(), X, Y, Z);
    int neighbourhoods = 0;
    for (int z = 0; z < Z; ++z)
      for (int y = 0; y < Y; ++y)
        for (int x = 0; x < X; ++x) {
          BrickRange u{1e9f, -1e9f};
          for (int c = std::max(z - 1, 0); c <= std::min(z + 1, Z - 1); ++c)
            for (int b = std::max(y - 1, 0); b <= std::min(y + 1, Y - 1); ++b)
              for (int a = std::max(x - 1, 0); a <= std::min(x + 1, X - 1); ++a) {
                const BrickRange& r = ranges[(std::size_t(c) * Y + b) * X + a];
                u.lo = std::min(u.lo, r.lo);
                u.hi = std::max(u.hi, r.hi);
              }
          const bool emptyNeighbourhood = !q.any(u.lo, u.hi);
          neighbourhoods += emptyNeighbourhood ? 1 : 0;
          ASSERT_EQ((f[(std::size_t(z) * Y + y) * X + x] >> kFineRadiusShift) >= 1, emptyNeighbourhood) << x << "," << y << "," << z;
        }
    EXPECT_GT(neighbourhoods, 0);
    EXPECT_LT(neighbourhoods, X * Y * Z);
  }
}

TEST(RenderKernel, OpacityRangeQueryIsConservative) {
  BakedTf baked(test::oneBand(100, 110, 120, 130, 1, 1, 1, 1), 0.f, 255.f, BakeOptions{256});
  auto prefix = opacityPrefix(baked.view().entries, 256);
  OpacityRangeView q{prefix.data(), 256, 0.f, 255.f};
  EXPECT_FALSE(q.any(0.f, 99.f));
  EXPECT_FALSE(q.any(131.f, 255.f));
  EXPECT_TRUE(q.any(0.f, 100.5f));  // table interpolation between 100 and 101 is non-zero
  EXPECT_TRUE(q.any(115.f, 115.f));
  EXPECT_TRUE(q.any(129.5f, 200.f));
  EXPECT_TRUE(q.any(-50.f, 400.f));
}

TEST(RenderKernel, NamedViewConventions) {
  VolumeGeometry g{Mat4::scale({1, 1, 2}), 11, 21, 11};  // centre (5, 10, 10) mm
  ViewSpec v;
  v.view = NamedView::Anterior;
  Camera c = makeViewCamera(v, g);
  // In front of the face (+y, anterior), looking posteriorly, up superior, image right = patient left.
  EXPECT_GT(c.position.y, 10.f);
  EXPECT_NEAR(c.position.x, 5.f, 1e-4);
  EXPECT_NEAR(c.forward.y, -1.f, 1e-6);
  EXPECT_NEAR(c.up.z, 1.f, 1e-6);
  EXPECT_NEAR(c.right.x, -1.f, 1e-6);
  // The framing is VTK's ResetCamera: d = r / sin(15 deg), r = half the box diagonal.
  double r = 0.5 * std::sqrt(10.0 * 10 + 20 * 20 + 20 * 20);
  EXPECT_NEAR(c.position.y - 10.0, r / std::sin(15.0 * 3.14159265358979 / 180.0), 1e-3);
  v.view = NamedView::Left;
  c = makeViewCamera(v, g);
  EXPECT_LT(c.position.x, 5.f);
  EXPECT_NEAR(c.forward.x, 1.f, 1e-6);
  v.view = NamedView::Superior;
  c = makeViewCamera(v, g);
  EXPECT_GT(c.position.z, 10.f);
  EXPECT_NEAR(c.up.y, 1.f, 1e-6);
  // Azimuth +90 from anterior: right-hand rule about superior takes the camera to the left (-x).
  v.view = NamedView::Anterior;
  v.azimuthDeg = 90;
  c = makeViewCamera(v, g);
  EXPECT_NEAR(c.forward.x, 1.f, 1e-6);
  // Elevation +30: the camera moves up and looks down.
  v.azimuthDeg = 0;
  v.elevationDeg = 30;
  c = makeViewCamera(v, g);
  EXPECT_NEAR(c.forward.z, -0.5f, 1e-5);
  EXPECT_GT(c.up.z, 0.8f);
  EXPECT_LT(c.up.y, 0.f);  // tilted away from the camera, which sits in front (+y)
}

TEST(RenderKernel, JitterIsDeterministicAndUniform) {
  double sum = 0;
  for (std::uint32_t y = 0; y < 64; ++y)
    for (std::uint32_t x = 0; x < 64; ++x) {
      float j = pixelJitter(x, y);
      ASSERT_GE(j, 0.f);
      ASSERT_LT(j, 1.f);
      ASSERT_EQ(j, pixelJitter(x, y));
      sum += j;
    }
  EXPECT_NEAR(sum / 4096.0, 0.5, 0.02);
}

TEST(RenderKernel, TrilinearIsExactOnLinearData) {
  Volume v(Dims{4, 5, 6}, VoxelType::Int16);
  auto* d = v.dataAs<std::int16_t>();
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 4; ++i) d[v.index(i, j, k)] = std::int16_t(3 * i - 2 * j + 5 * k);
  TrilinearSampler<std::int16_t> s{d, GridShape{4, 5, 6}, 2.f, -7.f, {}};
  s.modelGradFromVoxelGrad.m[0][0] = s.modelGradFromVoxelGrad.m[1][1] = s.modelGradFromVoxelGrad.m[2][2] = 1.f;
  Vec3f p{1.25f, 2.5f, 3.75f};
  EXPECT_NEAR(s.sample(p), 2.f * (3 * 1.25f - 2 * 2.5f + 5 * 3.75f) - 7.f, 1e-4);
  Vec3f g = s.gradient(p);
  EXPECT_NEAR(g.x, 6.f, 1e-4);
  EXPECT_NEAR(g.y, -4.f, 1e-4);
  EXPECT_NEAR(g.z, 10.f, 1e-4);
  // Out-of-box positions clamp to the border instead of reading outside.
  EXPECT_NEAR(s.sample(Vec3f{-3.f, 0.f, 0.f}), -7.f, 1e-4);
}

}  // namespace
}  // namespace ll::render
