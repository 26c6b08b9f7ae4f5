// The skipping grid's ranges (render/common/brick_grid.hpp): the one-pass, two-level build
// against the definition, block by block (the min and max over the block's voxels and its
// border, clamped, rescaled), on volumes of every voxel type with sizes that are no multiple of
// the blocks, a negative slope, a one-voxel axis and NaN voxels; and the brick flags.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "core/volume.hpp"
#include "render/common/brick_grid.hpp"
#include "render/common/step_tables.hpp"
#include "transfer/baked_tf.hpp"
#include "phantoms.hpp"

namespace ll::render {
namespace {

// The definition: block k of edge B covers voxels [k*B - border, (k+1)*B + border] per axis,
// clamped; NaN voxels left out.
BrickRange referenceRange(const Volume& v, int B, int border, int kx, int ky, int kz) {
  const int nx = int(v.dims().x), ny = int(v.dims().y), nz = int(v.dims().z);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int z = std::max(kz * B - border, 0); z <= std::min((kz + 1) * B + border, nz - 1); ++z)
    for (int y = std::max(ky * B - border, 0); y <= std::min((ky + 1) * B + border, ny - 1); ++y)
      for (int x = std::max(kx * B - border, 0); x <= std::min((kx + 1) * B + border, nx - 1); ++x) {
        const double s = v.storedAt(v.index(x, y, z));
        if (std::isnan(s)) continue;
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
  double a = v.slope() * lo + v.intercept(), b = v.slope() * hi + v.intercept();
  if (a > b) std::swap(a, b);
  return BrickRange{float(a), float(b)};
}

void expectLevel(const Volume& v, const RangeLevel& L) {
  ASSERT_EQ(L.ranges.size(), std::size_t(L.bx) * L.by * L.bz);
  EXPECT_EQ(L.bx, blockCount(int(v.dims().x), L.size));
  EXPECT_EQ(L.bz, blockCount(int(v.dims().z), L.size));
  int bad = 0;
  for (int z = 0; z < L.bz; ++z)
    for (int y = 0; y < L.by; ++y)
      for (int x = 0; x < L.bx; ++x) {
        const BrickRange want = referenceRange(v, L.size, L.border, x, y, z);
        const BrickRange got = L.ranges[(std::size_t(z) * L.by + y) * L.bx + x];
        if (got.lo != want.lo || got.hi != want.hi) {
          if (++bad <= 3)
            ADD_FAILURE() << "block " << x << "," << y << "," << z << " of edge " << L.size << ": [" << got.lo << ", "
                          << got.hi << "], want [" << want.lo << ", " << want.hi << "]";
        }
      }
  EXPECT_EQ(bad, 0);
}

template <class T>
std::shared_ptr<Volume> noiseVolume(Dims d, VoxelType type, double lo, double hi, unsigned seed) {
  auto v = std::make_shared<Volume>(d, type);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  T* p = static_cast<T*>(v->data());
  for (std::int64_t i = 0; i < v->voxelCount(); ++i) p[i] = T(u(rng));
  return v;
}

TEST(BrickGrid, BothLevelsMatchTheDefinitionForEveryVoxelType) {
  const Dims d{37, 29, 23};  // no multiple of 8 or 2
  std::vector<std::shared_ptr<Volume>> vols = {
      noiseVolume<std::uint8_t>(d, VoxelType::UInt8, 0, 255, 1),
      noiseVolume<std::int16_t>(d, VoxelType::Int16, -1024, 3000, 2),
      noiseVolume<std::uint16_t>(d, VoxelType::UInt16, 0, 65535, 3),
      noiseVolume<std::int32_t>(d, VoxelType::Int32, -100000, 100000, 4),
      noiseVolume<float>(d, VoxelType::Float32, -1.5, 2.5, 5),
  };
  vols[2]->setRescale(-0.5, 100.0);  // a negative slope swaps the ends
  for (const auto& v : vols) {
    SCOPED_TRACE(std::string(voxelTypeName(v->type())));
    const BrickGrid g = buildBrickGrid(*v, 8, 2);
    EXPECT_EQ(g.bricks.size, 8);
    EXPECT_EQ(g.bricks.border, 1);
    EXPECT_EQ(g.fine.size, 2);
    EXPECT_EQ(g.fine.border, 0);
    expectLevel(*v, g.bricks);
    expectLevel(*v, g.fine);
  }
}

TEST(BrickGrid, OtherSizesFlatAxesAndNaN) {
  auto v = noiseVolume<float>(Dims{19, 1, 40}, VoxelType::Float32, 0, 1, 6);
  float* p = static_cast<float*>(v->data());
  p[0] = std::numeric_limits<float>::quiet_NaN();  // the first voxel of a block (the folds' seed)
  p[19 * 17 + 5] = std::numeric_limits<float>::quiet_NaN();
  for (auto [B, F] : {std::pair{8, 2}, std::pair{16, 4}, std::pair{4, 2}, std::pair{8, 0}, std::pair{8, 3}}) {
    SCOPED_TRACE(std::to_string(B) + "/" + std::to_string(F));
    const BrickGrid g = buildBrickGrid(*v, B, F);
    EXPECT_EQ(g.bricks.by, 1);
    expectLevel(*v, g.bricks);
    const bool fine = F == 2 || F == 4;  // powers of two below the brick
    EXPECT_EQ(g.fine.ranges.empty(), !fine);
    if (fine) expectLevel(*v, g.fine);
  }
  for (const auto& r : buildBrickGrid(*v, 8, 2).fine.ranges) EXPECT_FALSE(std::isnan(r.lo) || std::isnan(r.hi));
}

TEST(BrickGrid, HeadPhantomFlagsFollowTheTransferFunction) {
  auto v = test::headPhantom(48, 56, 40);
  const BrickGrid g = buildBrickGrid(*v, 8, 2);
  expectLevel(*v, g.bricks);
  const ValueRange vr = v->valueRange();
  BakedTf baked(test::oneBand(900, 1000, 3000, 3100, 1, 1, 1, 1), float(vr.min), float(vr.max));
  const TfTableView t = baked.view();
  const std::vector<std::int32_t> prefix = opacityPrefix(t.entries, t.size);
  const OpacityRangeView range{prefix.data(), t.size, t.lo, t.hi};
  const std::vector<std::uint8_t> flags = brickFlags(g.bricks.ranges, range);
  ASSERT_EQ(flags.size(), g.bricks.ranges.size());
  std::size_t visible = 0;
  for (std::size_t i = 0; i < flags.size(); ++i) {
    EXPECT_EQ(flags[i], range.any(g.bricks.ranges[i].lo, g.bricks.ranges[i].hi) ? 1 : 0);
    visible += flags[i];
  }
  // The band picks the phantom's bone: some bricks, not all.
  EXPECT_GT(visible, 0u);
  EXPECT_LT(visible, flags.size());
}

}  // namespace
}  // namespace ll::render
