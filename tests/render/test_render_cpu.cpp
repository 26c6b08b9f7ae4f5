// The CPU renderer on phantoms: background, silhouettes, SIMD levels, skipping, progressive.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>

#include "phantoms.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "render/kernel/camera_setup.hpp"

namespace ll::render {
namespace {

TEST(CpuRenderer, EmptyVolumeGivesTheBackground) {
  auto vol = test::constantVolume(24, 0);
  CpuRenderer r(vol, {.threads = 2});
  r.setTransferFunction(test::oneBand(50, 60, 200, 255, 1, 1, 1, 1));
  EXPECT_EQ(r.visibleBrickShare(), 0.0);
  RenderSettings s;
  s.background = Rgbaf{10 / 255.f, 20 / 255.f, 30 / 255.f, 1.f};
  Image img;
  FrameStats st = r.render(makeViewCamera(ViewSpec{.width = 40, .height = 30}, r.geometry()), s, img);
  ASSERT_EQ(img.width(), 40);
  ASSERT_EQ(img.height(), 30);
  for (std::size_t i = 0; i < img.pixelCount(); ++i) ASSERT_EQ(img.data()[i], (Rgba8{10, 20, 30, 255}));
  EXPECT_EQ(st.samples, 0u);  // every brick skipped
  EXPECT_GT(st.skipped, 0u);
  // The same with skipping off: samples taken, nothing composited.
  s.emptySpaceSkipping = false;
  st = r.render(makeViewCamera(ViewSpec{.width = 40, .height = 30}, r.geometry()), s, img);
  EXPECT_GT(st.samples, 0u);
  for (std::size_t i = 0; i < img.pixelCount(); ++i) ASSERT_EQ(img.data()[i], (Rgba8{10, 20, 30, 255}));
}

// Radius (pixels) of the silhouette from its area.
double silhouetteRadius(const Image& img) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < img.pixelCount(); ++i) n += img.data()[i].a > 127 ? 1 : 0;
  return std::sqrt(double(n) / 3.14159265358979);
}

TEST(CpuRenderer, SphereSilhouetteHasTheProjectedRadius) {
  const int n = 64;
  const double R = 20.0;
  auto vol = test::sphereVolume(n, R);
  CpuRenderer r(vol, {.threads = 2});
  r.setTransferFunction(test::oneBand(128, 128, 255, 255, 1, 1, 1, 1));
  RenderSettings s;
  s.background = Rgbaf{0, 0, 0, 0};
  s.shading = false;
  Image img;
  for (Projection proj : {Projection::Orthographic, Projection::Perspective}) {
    ViewSpec v{.view = NamedView::Left, .zoom = 1.5, .projection = proj, .width = 160, .height = 160};
    Camera cam = makeViewCamera(v, r.geometry());
    r.render(cam, s, img);
    double expect;
    double c = 0.5 * (n - 1);
    if (proj == Projection::Orthographic) {
      expect = R / cam.orthoHalfHeight * 0.5 * v.height;
    } else {
      double dist = std::abs(double(cam.position.x) - c);
      expect = std::tan(std::asin(R / dist)) / cam.tanHalfFovY * 0.5 * v.height;
    }
    EXPECT_NEAR(silhouetteRadius(img), expect, 1.0) << (proj == Projection::Orthographic ? "ortho" : "perspective");
    EXPECT_GT(expect, 30.0);
  }
}

TEST(CpuRenderer, SimdLevelsAgreeWithScalar) {
  auto vol = test::headPhantom();
  CpuRenderer r(vol, {.threads = 2, .simd = SimdLevel::Scalar});
  r.setTransferFunction(test::ctPhantomTf());
  RenderSettings s;
  Camera cam = makeViewCamera(ViewSpec{.azimuthDeg = 30, .elevationDeg = 20, .width = 96, .height = 96}, r.geometry());
  Image ref, img;
  r.render(cam, s, ref);
  for (SimdLevel level : {SimdLevel::Avx2, SimdLevel::Avx512}) {
    r.setSimdLevel(level);
    if (r.simdLevel() != level) continue;  // not on this CPU / build
    r.render(cam, s, img);
    test::ImageDiff d = test::compareImages(ref, img, 2);
    // FMA contraction changes the last bits of the sums, nothing more.
    EXPECT_LE(d.maxDiff, 3) << simdLevelName(level);
    EXPECT_LT(d.meanDiff, 0.05) << simdLevelName(level);
    EXPECT_LT(d.badShare, 0.002) << simdLevelName(level);
  }
}

TEST(CpuRenderer, SkippingDoesNotChangeTheImage) {
  auto vol = test::headPhantom();
  CpuRenderer r(vol, {.threads = 2});
  r.setTransferFunction(test::ctPhantomTf());
  EXPECT_LT(r.visibleBrickShare(), 0.95);
  RenderSettings on, off;
  off.emptySpaceSkipping = false;
  Camera cam = makeViewCamera(ViewSpec{.azimuthDeg = -40, .elevationDeg = 10, .width = 96, .height = 96}, r.geometry());
  Image a, b;
  FrameStats sa = r.render(cam, on, a);
  FrameStats sb = r.render(cam, off, b);
  // Samples sit on the same t grid with or without skipping and skipped bricks hold no non-zero
  // opacity, so the images are identical (tolerance: 0 per channel).
  test::ImageDiff d = test::compareImages(a, b, 0);
  EXPECT_EQ(d.maxDiff, 0);
  EXPECT_GT(sa.skipped, 0u);
  EXPECT_LT(sa.samples, sb.samples);
  EXPECT_EQ(sb.skipped, 0u);
  // Changing the TF re-classifies the bricks: a TF that only shows air makes the air visible.
  r.setTransferFunction(test::oneBand(-1200, -1100, -900, -800, 1, 1, 1, 0.01f));
  FrameStats sc = r.render(cam, on, a);
  FrameStats sd = r.render(cam, off, b);
  EXPECT_EQ(test::compareImages(a, b, 0).maxDiff, 0);
  EXPECT_GT(sc.samples, sa.samples);
  (void)sd;
}

TEST(CpuRenderer, GradientModesAgree) {
  auto vol = test::headPhantom();
  RenderSettings s;
  Camera cam;
  Image a, b;
  {
    CpuRenderer r(vol, {.threads = 2, .gradients = GradientMode::Precomputed});
    r.setTransferFunction(test::ctPhantomTf());
    cam = makeViewCamera(ViewSpec{.azimuthDeg = 20, .width = 80, .height = 80}, r.geometry());
    r.render(cam, s, a);
    EXPECT_GT(r.gradientBuildMs(), 0.0);
  }
  {
    CpuRenderer r(vol, {.threads = 2, .gradients = GradientMode::OnTheFly});
    r.setTransferFunction(test::ctPhantomTf());
    r.render(cam, s, b);
  }
  // Interpolated voxel gradients vs central differences of the interpolated field: close, not equal.
  test::ImageDiff d = test::compareImages(a, b, 16);
  EXPECT_LT(d.meanDiff, 3.0);
  EXPECT_LT(d.badShare, 0.05);
}

TEST(CpuRenderer, CoarseModeIsCheaperAndClose) {
  auto vol = test::headPhantom();
  CpuRenderer r(vol, {.threads = 2});
  r.setTransferFunction(test::ctPhantomTf());
  RenderSettings fine;
  RenderSettings coarse = coarseSettings(fine);
  Camera cam = makeViewCamera(ViewSpec{.width = 96, .height = 96}, r.geometry());
  Image a, b;
  FrameStats sf = r.render(cam, fine, a);
  FrameStats sc = r.render(cam, coarse, b);
  ASSERT_EQ(b.width(), 96);
  EXPECT_EQ(sc.width, 48);
  EXPECT_LT(sc.samples * 5, sf.samples);  // 1/4 of the rays, 1/2 of the samples per ray
  test::ImageDiff d = test::compareImages(a, b, 40);
  EXPECT_LT(d.meanDiff, 12.0);
  EXPECT_LT(d.badShare, 0.15);
}

TEST(CpuRenderer, CancelledFrameReportsIt) {
  auto vol = test::headPhantom();
  CpuRenderer r(vol, {.threads = 2});
  r.setTransferFunction(test::ctPhantomTf());
  std::atomic<bool> cancel{true};
  Image img;
  FrameStats st = r.render(makeViewCamera(ViewSpec{.width = 64, .height = 64}, r.geometry()), RenderSettings{}, img,
                           RenderControl{&cancel});
  EXPECT_TRUE(st.cancelled);
  EXPECT_EQ(st.rays, 0u);
}

TEST(CpuRenderer, ModelPoseRotatesTheVolume) {
  // Turning the model by +90 deg about superior looks like turning the camera by -90 deg.
  auto vol = test::headPhantom();
  CpuRenderer r(vol, {.threads = 2});
  r.setTransferFunction(test::ctPhantomTf());
  RenderSettings s;
  s.jitter = false;
  Vec3 c;
  double rad;
  volumeSphere(r.geometry(), c, rad);
  Mat4 pose = poseAboutCentre(rotationMatrix({0, 0, 1}, 3.14159265358979 / 2), c, {0, 0, 0});
  Image a, b;
  r.render(makeViewCamera(ViewSpec{.width = 64, .height = 64}, r.geometry(), pose), pose, s, a);
  r.render(makeViewCamera(ViewSpec{.azimuthDeg = -90, .width = 64, .height = 64}, r.geometry()), s, b);
  test::ImageDiff d = test::compareImages(a, b, 8);
  EXPECT_LT(d.badShare, 0.01);
}


// Pre-integration (Engel 2001) keeps a layer thinner than the step: a TF band 30 values wide on
// the sphere phantom (40 values per voxel) is a shell 0.75 voxel thick; at step 4 the plain
// classification hits it on a few rays only, the pre-integrated one on all of them.
TEST(CpuRenderer, PreintegratedKeepsAThinShellAtALargeStep) {
  auto vol = test::sphereVolume(64, 20.0);
  CpuRenderer r(vol, {.threads = 2});
  r.setTransferFunction(test::oneBand(100, 110, 120, 130, 1.f, 0.8f, 0.6f, 1.f));
  RenderSettings s;
  s.shading = false;
  Camera cam = makeViewCamera(ViewSpec{.view = NamedView::Anterior, .zoom = 1.5, .width = 96, .height = 96}, r.geometry());
  Image ref, plain, pre, preFine;
  s.stepVoxels = 0.125f;
  r.render(cam, s, ref);
  s.stepVoxels = 4.f;
  r.render(cam, s, plain);
  s.preintegrated = true;
  r.render(cam, s, pre);
  s.stepVoxels = 0.125f;
  r.render(cam, s, preFine);
  test::ImageDiff dPlain = test::compareImages(plain, ref, 24), dPre = test::compareImages(pre, ref, 24),
                  dFine = test::compareImages(preFine, ref, 24);
  std::printf("mean |diff| vs step 0.125: plain step 4 %.2f, pre-integrated step 4 %.2f, pre-integrated step 0.125 %.2f\n",
              dPlain.meanDiff, dPre.meanDiff, dFine.meanDiff);
  std::printf("bad share (> 24/255): plain %.3f, pre-integrated %.3f\n", dPlain.badShare, dPre.badShare);
  // Measured: plain 24.9, pre-integrated 0.33 (of 255, mean over RGB); fine step 0.28.
  EXPECT_GT(dPlain.meanDiff, 10.0);
  EXPECT_LT(dPre.meanDiff, 1.0);
  EXPECT_LT(dPre.badShare, 0.01);
  EXPECT_LT(dFine.meanDiff, 0.5);  // at a fine step both classifications agree
}

}  // namespace
}  // namespace ll::render
