// The renderer's memory: the budget and the gradient storage it picks, what memoryBytes() says
// against the process's resident memory, the refusal of a cap too small, compact gradients
// against the 8-byte records, and frames before and after a background gradient build.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "core/error.hpp"
#include "phantoms.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "render/kernel/camera_setup.hpp"

namespace ll::render {
namespace {

constexpr std::uint64_t kMiB = std::uint64_t(1) << 20;

// Resident set of this process (bytes), from /proc/self/statm.
std::uint64_t residentBytes() {
  std::ifstream f("/proc/self/statm");
  std::uint64_t size = 0, resident = 0;
  f >> size >> resident;
  return resident * std::uint64_t(sysconf(_SC_PAGESIZE));
}

bool sameImage(const Image& a, const Image& b) { return test::compareImages(a, b, 0).maxDiff == 0; }

Camera cameraFor(const CpuRenderer& r, int size = 72) {
  return makeViewCamera(ViewSpec{.azimuthDeg = 25, .elevationDeg = 10, .width = size, .height = size},
                        r.geometry());
}

TEST(RendererMemory, BudgetIsTheVolumePlusSlackWithAFloor) {
  EXPECT_EQ(defaultRendererBudget(0), 768 * kMiB);
  EXPECT_EQ(defaultRendererBudget(600 * kMiB), 768 * kMiB);
  EXPECT_EQ(defaultRendererBudget(std::uint64_t(2) << 30), (std::uint64_t(2) << 30) + 128 * kMiB);
  EXPECT_EQ(gradientGridBytes(GradientStorage::Records, 1000), 8000u);
  EXPECT_EQ(gradientGridBytes(GradientStorage::Compact, 1000), 4000u);
  EXPECT_EQ(gradientGridBytes(GradientStorage::None, 1000), 0u);
}

TEST(RendererMemory, AutoStorageStepsDownToWhatFitsTheCap) {
  auto vol = test::headPhantom(128, 128, 128);  // records 16 MiB, compact 8 MiB
  const std::int64_t n = vol->voxelCount();
  // A cap the skipping grids and the records fit in, then only compact, then neither (a cap
  // covers the volume too).
  const std::uint64_t grids = 3 * kMiB;  // a little more than this volume's grids (2.4 MiB)
  auto storageFor = [&](std::uint64_t cap) {
    CpuRenderer r(vol, {.threads = 1, .memoryCap = cap ? cap + vol->byteSize() : 0});
    return r.gradientStorage();
  };
  EXPECT_EQ(storageFor(0), GradientStorage::Records);  // the default budget
  EXPECT_EQ(storageFor(kRendererTableAllowance + grids + gradientGridBytes(GradientStorage::Records, n)),
            GradientStorage::Records);
  EXPECT_EQ(storageFor(kRendererTableAllowance + grids + gradientGridBytes(GradientStorage::Compact, n)),
            GradientStorage::Compact);
  EXPECT_EQ(storageFor(kRendererTableAllowance + grids), GradientStorage::None);
  CpuRenderer otf(vol, {.threads = 1, .gradients = GradientMode::OnTheFly});
  EXPECT_EQ(otf.gradientStorage(), GradientStorage::None);
}

TEST(RendererMemory, RefusesACapTooSmallWithTheBytesNeeded) {
  auto vol = test::headPhantom(128, 128, 128);
  try {
    CpuRenderer r(vol, {.threads = 1, .memoryCap = 1000});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--mem-cap-gib"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("needs"), std::string::npos) << e.what();
  }
  // A forced storage over the cap is refused too (Auto would step down instead).
  EXPECT_THROW(CpuRenderer(vol, {.threads = 1,
                                 .gradientStorage = GradientStorage::Records,
                                 .memoryCap = kRendererTableAllowance + 3 * kMiB}),
               InputError);
}

TEST(RendererMemory, MemoryBytesIsWhatTheProcessHolds) {
  // 160^3 int16 (8 MiB): the records are 32 MiB, the skipping grids ~5 MiB.
  auto vol = test::headPhantom(160, 160, 160);
  const std::uint64_t before = residentBytes();
  CpuRenderer r(vol, {.threads = 2});
  r.setTransferFunction(test::ctPhantomTf());
  Image img;
  r.render(cameraFor(r), RenderSettings{}, img);
  r.waitForGradients();
  ASSERT_EQ(r.gradientStorage(), GradientStorage::Records);
  ASSERT_TRUE(r.gradientsReady());
  const std::uint64_t held = r.ownMemoryBytes();
  EXPECT_GE(held, gradientGridBytes(GradientStorage::Records, vol->voxelCount()));
  const double grown = double(residentBytes()) - double(before);
  // Thread stacks, the allocator's slack and the image come on top: a few MiB.
  EXPECT_NEAR(grown, double(held), 12.0 * double(kMiB)) << "held " << held << " grown " << grown;
}

TEST(RendererMemory, CompactGradientsLookLikeTheRecords) {
  auto vol = test::headPhantom(64, 72, 56);
  Image rec, cmp;
  Camera cam;
  for (GradientStorage s : {GradientStorage::Records, GradientStorage::Compact}) {
    CpuRenderer r(vol, {.threads = 2, .gradientStorage = s});
    r.setTransferFunction(test::ctPhantomTf());
    cam = cameraFor(r, 96);
    r.render(cam, RenderSettings{}, s == GradientStorage::Records ? rec : cmp);
    EXPECT_EQ(r.gradientStorage(), s);
    EXPECT_TRUE(r.gradientsReady());
  }
  const test::ImageDiff d = test::compareImages(rec, cmp, 8);
  EXPECT_GT(d.maxDiff, 0);  // a different encoding, really used
  EXPECT_LT(d.meanDiff, 0.25);
  EXPECT_LT(d.badShare, 0.005);
  // (A fixed int8 scale clamped at 4x the weighting reference gave a mean of 0.97 and 4 % of
  // the pixels off by more than 8 here: the clamp let noise steer the normals at the shells.)
}

TEST(RendererMemory, CompactGradientsForEveryVoxelType) {
  auto base = test::headPhantom(40, 44, 36);
  for (VoxelType t : {VoxelType::UInt8, VoxelType::UInt16, VoxelType::Int32, VoxelType::Float32}) {
    auto vol = std::make_shared<Volume>(base->dims(), t, base->worldFromVoxel());
    // HU + 1000, scaled into uint8 for the 8-bit volume (its TF scaled alike).
    const double k = t == VoxelType::UInt8 ? 0.1 : 1.0;
    for (std::int64_t i = 0; i < vol->voxelCount(); ++i) {
      const double v = std::clamp((base->storedAt(i) + 1000.0) * k, 0.0, t == VoxelType::UInt8 ? 255.0 : 1e6);
      dispatchVoxelType(
          t, [&](auto tag) { static_cast<decltype(tag)*>(vol->data())[i] = decltype(tag)(std::lround(v)); });
    }
    TransferFunction tf = test::ctPhantomTf();
    for (auto& b : tf.bands)
      for (float* c : {&b.shape.b0, &b.shape.b1, &b.shape.b2, &b.shape.b3}) *c = float((*c + 1000.0) * k);
    Image rec, cmp;
    for (GradientStorage s : {GradientStorage::Records, GradientStorage::Compact}) {
      CpuRenderer r(vol, {.threads = 2, .gradientStorage = s});
      r.setTransferFunction(tf);
      r.render(cameraFor(r), RenderSettings{}, s == GradientStorage::Records ? rec : cmp);
    }
    const test::ImageDiff d = test::compareImages(rec, cmp, 8);
    EXPECT_LT(d.meanDiff, 1.5) << voxelTypeName(t);
    EXPECT_LT(d.badShare, 0.03) << voxelTypeName(t);
  }
}

TEST(RendererMemory, FramesBeforeTheBackgroundBuildAreOnTheFlyThenUseTheGrid) {
  auto vol = test::headPhantom();
  const RenderSettings s;
  Image otf, sync, first, second;
  Camera cam;
  {
    CpuRenderer r(vol, {.threads = 2, .gradients = GradientMode::OnTheFly});
    r.setTransferFunction(test::ctPhantomTf());
    cam = cameraFor(r);
    r.render(cam, s, otf);
  }
  {
    CpuRenderer r(vol, {.threads = 2});  // small: built before the first frame
    r.setTransferFunction(test::ctPhantomTf());
    r.render(cam, s, sync);
    EXPECT_TRUE(r.gradientsReady());
  }
  CpuRenderer r(vol, {.threads = 2, .asyncGradientVoxels = 0});  // every volume counts as big
  r.setTransferFunction(test::ctPhantomTf());
  RenderSettings flat = s;
  flat.shading = false;
  r.render(cam, flat, first);  // unshaded frames need no grid and start no build
  EXPECT_FALSE(r.gradientsReady());
  EXPECT_EQ(r.gradientBuildMs(), 0.0);
  r.render(cam, s, first);  // on the fly
  EXPECT_TRUE(sameImage(first, otf));
  EXPECT_FALSE(r.gradientsReady());
  r.render(cam, s, first);  // on the fly; a second shaded frame starts the build after it
  EXPECT_TRUE(sameImage(first, otf));
  r.waitForGradients();
  EXPECT_TRUE(r.gradientsReady());
  EXPECT_GT(r.gradientBuildMs(), 0.0);
  r.render(cam, s, second);
  EXPECT_TRUE(sameImage(second, sync));
  EXPECT_FALSE(sameImage(second, otf));
}

TEST(RendererMemory, DestroyingDuringABackgroundBuildCancelsIt) {
  auto vol = test::headPhantom(96, 96, 96);
  for (int i = 0; i < 3; ++i) {
    CpuRenderer r(vol, {.threads = 2, .asyncGradientVoxels = 0});
    r.setTransferFunction(test::ctPhantomTf());
    Image img;
    r.render(cameraFor(r, 16), RenderSettings{}, img);
    r.render(cameraFor(r, 16), RenderSettings{}, img);
    // r goes out of scope while its grid may still be building: the build stops and is joined.
  }
  SUCCEED();
}

}  // namespace
}  // namespace ll::render
