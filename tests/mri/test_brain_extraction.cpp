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

TEST(SphereMesh, SelfIntersectionFindsAFoldNotACloseApproach) {
  SurfaceMesh m = icosphere(3);
  for (auto& v : m.vertices) v = v * 20.0;
  EXPECT_FALSE(selfIntersects(m));
  // Squash into a thin disc: the two sides come within 0.4 mm but do not cross.
  SurfaceMesh flat = m;
  for (auto& v : flat.vertices) v.z *= 0.01;
  EXPECT_FALSE(selfIntersects(flat));
  // Push the north pole through the south side: its edges now pierce the lower sheet.
  std::size_t top = 0;
  for (std::size_t v = 1; v < m.vertices.size(); ++v)
    if (m.vertices[v].z > m.vertices[top].z) top = v;
  SurfaceMesh folded = m;
  folded.vertices[top] = Vec3(0.3, 0.2, -30.0);
  EXPECT_TRUE(selfIntersects(folded));
}

TEST(BrainExtraction, DarkPocketAtTheBaseIsLeftOut) {
  // An air pocket (a sinus) pressed into the bottom of the brain: the smooth surface bridges
  // it, the dark-pocket peel must take it out again.
  test::Phantom ph = test::makePhantom({});
  const FloatGrid& g = ph.image;
  const Vec3 c(0.5 * double(g.nx() - 1) * g.spacing.x, 0.5 * double(g.ny() - 1) * g.spacing.y,
               0.5 * double(g.nz() - 1) * g.spacing.z - 46.0);
  MaskGrid pocket = MaskGrid::like(g);
  std::int64_t inBrain = 0;
  for (std::int64_t k = 0; k < g.nz(); ++k)
    for (std::int64_t j = 0; j < g.ny(); ++j)
      for (std::int64_t i = 0; i < g.nx(); ++i) {
        const Vec3 q(double(i) * g.spacing.x, double(j) * g.spacing.y, double(k) * g.spacing.z);
        if (length(q - c) < 10.0) {
          ph.image(i, j, k) = 0.f;
          pocket(i, j, k) = 1;
          inBrain += ph.brain(i, j, k);
          ph.brain(i, j, k) = 0;
        }
      }
  ASSERT_GT(inBrain, 100);
  BrainExtractionResult r = extractBrain(ph.image, Vec3(0, 0, 1), {});
  std::int64_t kept = 0;
  for (std::int64_t n = 0; n < g.size(); ++n) kept += pocket[n] && r.mask[n];
  EXPECT_LT(double(kept), 0.1 * double(inBrain));
  EXPECT_GT(dice(r.mask, ph.brain), 0.95);
}
