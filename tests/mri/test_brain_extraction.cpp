#include <gtest/gtest.h>

#include "mri/brain_extraction.hpp"
#include "mri/metrics.hpp"
#include "mri/morphology.hpp"
#include "mri/sphere_mesh.hpp"
#include "phantom.hpp"

using namespace ll;
using namespace ll::mri;

TEST(SphereMesh, IcosphereCountsAndVoxelisedVolume) {
  SurfaceMesh m = icosphere(4);
  EXPECT_EQ(m.vertices.size(), 2562u);
  EXPECT_EQ(m.triangles.size(), 5120u);
  // A sphere of radius 30 mm on a 1.5 mm grid: the voxelised volume is 4/3 pi r^3 within 2 %
  // (the polyhedron is inscribed, slightly smaller than the sphere).
  const Vec3 c(45, 45, 45);
  for (auto& v : m.vertices) v = c + v * 30.0;
  MaskGrid mask = voxelise(m, Dims{61, 61, 61}, Vec3{1.5, 1.5, 1.5});
  double n = 0;
  for (auto x : mask.v) n += x;
  const double vol = n * 1.5 * 1.5 * 1.5, exact = 4.0 / 3.0 * 3.14159265 * 27000.0;
  EXPECT_NEAR(vol / exact, 1.0, 0.02);
}

TEST(Morphology, FillHolesAndDistance) {
  MaskGrid m(Dims{20, 20, 20}, Vec3{1, 1, 2});
  for (int k = 5; k < 15; ++k)
    for (int j = 5; j < 15; ++j)
      for (int i = 5; i < 15; ++i) m(i, j, k) = 1;
  m(10, 10, 10) = 0;  // an interior hole
  MaskGrid f = fillHoles(m);
  EXPECT_EQ(f(10, 10, 10), 1);
  EXPECT_EQ(f(2, 2, 2), 0);
  MaskGrid one(Dims{9, 9, 9}, Vec3{1, 2, 3});
  one(4, 4, 4) = 1;
  FloatGrid d2 = distanceSquaredMm(one);
  EXPECT_FLOAT_EQ(d2(7, 4, 4), 9.f);        // 3 voxels * 1 mm
  EXPECT_FLOAT_EQ(d2(4, 6, 4), 16.f);       // 2 voxels * 2 mm
  EXPECT_FLOAT_EQ(d2(4, 4, 5), 9.f);        // 1 voxel * 3 mm
  EXPECT_FLOAT_EQ(d2(5, 5, 5), 1.f + 4.f + 9.f);
}

TEST(BrainExtraction, PhantomRecoversBrainIsotropic) {
  test::Phantom ph = test::makePhantom({});
  BrainExtractionResult r = extractBrain(ph.image, Vec3(0, 0, 1), {});
  EXPECT_GT(dice(r.mask, ph.brain), 0.95);
  EXPECT_FALSE(r.selfIntersecting);
}

TEST(BrainExtraction, PhantomRecoversBrainAnisotropicBiased) {
  test::PhantomSpec s;
  s.dims = Dims{120, 130, 48};
  s.spacing = Vec3{1.2, 1.1, 3.0};
  s.bias = 0.3;
  test::Phantom ph = test::makePhantom(s);
  BrainExtractionResult r = extractBrain(ph.image, Vec3(0, 0, 1), {});
  EXPECT_GT(dice(r.mask, ph.brain), 0.95);
}
