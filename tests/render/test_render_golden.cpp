// Golden images of the real CT and MRI (128 x 128). Regenerate deliberately, and look at them:
//   LAYERLENS_REGEN_GOLDEN=1 build/tests/render/test_render --gtest_filter='Golden*'
// (writes tests/render/golden/*.png; the CT must show a head with skin and bone, the face towards
// the viewer in the anterior view).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "io/png.hpp"
#include "io/volume_io.hpp"
#include "phantoms.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "support/test_data.hpp"
#include "transfer/tf_io.hpp"

namespace ll::render {
namespace {

struct GoldenCase {
  const char* name;
  const char* volume;
  const char* tf;
  NamedView view;
  double azimuth, elevation;
};

void checkGolden(const GoldenCase& g) {
  auto path = test::dataPath(g.volume);
  LL_REQUIRE_DATA(path);
  auto vol = std::make_shared<const Volume>(io::readVolume(path));
  CpuRenderer r(vol, {.threads = 2});
  // The VTK harness's trapezoid files sit beside the data (../shared/baselines next to
  // ../shared/data); follow LAYERLENS_DATA when it points elsewhere.
  std::filesystem::path tf = std::filesystem::path(LAYERLENS_VTK_TF) / g.tf;
  if (!std::filesystem::exists(tf)) tf = test::dataRoot() / ".." / "baselines" / "vtk" / "tf" / g.tf;
  LL_REQUIRE_DATA(tf);
  r.setTransferFunction(loadTransferFunction(tf.string()));
  ViewSpec v{.view = g.view, .azimuthDeg = g.azimuth, .elevationDeg = g.elevation, .width = 128, .height = 128};
  Image img;
  r.render(makeViewCamera(v, r.geometry()), RenderSettings{}, img);
  std::filesystem::path golden = std::filesystem::path(LAYERLENS_RENDER_GOLDEN) / (std::string(g.name) + ".png");
  io::writePng(img, test::scratchDir() / (std::string(g.name) + ".png"));
  if (const char* e = std::getenv("LAYERLENS_REGEN_GOLDEN"); e && *e == '1') {
    io::writePng(img, golden);
    GTEST_SKIP() << "regenerated " << golden;
  }
  ASSERT_TRUE(std::filesystem::exists(golden)) << golden;
  Image ref = io::readPng(golden);
  // Per pixel: 6/255 per channel (float order across SIMD levels and compilers); at most 1 % of
  // the pixels above it (edges where a sample falls on the other side of an isosurface).
  test::ImageDiff d = test::compareImages(img, ref, 6);
  EXPECT_LT(d.badShare, 0.01) << g.name << " max " << d.maxDiff << " mean " << d.meanDiff;
  EXPECT_LT(d.meanDiff, 1.0) << g.name;
  // Not a blank frame: the head covers a good part of the image.
  std::size_t covered = 0;
  for (std::size_t i = 0; i < img.pixelCount(); ++i) covered += img.data()[i].r > 40 ? 1 : 0;
  EXPECT_GT(double(covered) / double(img.pixelCount()), 0.15) << g.name;
}

// The ray packets (AVX2 / AVX-512, render/cpu/packet_march.hpp) against the scalar march on the
// real CT, shaded and unshaded, at an oblique view: the same sample positions, so the same image
// up to float order and the binary16 colour table, and the same number of shaded samples.
TEST(Packets, AgreeWithScalarOnTheCt) {
  auto path = test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  LL_REQUIRE_DATA(path);
  std::filesystem::path tf = std::filesystem::path(LAYERLENS_VTK_TF) / "ct_head_hu.txt";
  if (!std::filesystem::exists(tf)) tf = test::dataRoot() / ".." / "baselines" / "vtk" / "tf" / "ct_head_hu.txt";
  LL_REQUIRE_DATA(tf);
  auto vol = std::make_shared<const Volume>(io::readVolume(path));
  CpuRenderer r(vol, {.threads = 2, .simd = SimdLevel::Scalar});
  r.setTransferFunction(loadTransferFunction(tf.string()));
  if (detectSimdLevel() == SimdLevel::Scalar) GTEST_SKIP() << "no AVX2 on this CPU / build: no packets to compare";
  ViewSpec v{.view = NamedView::Anterior, .azimuthDeg = 35, .elevationDeg = 15, .width = 192, .height = 160};
  const Camera cam = makeViewCamera(v, r.geometry());
  for (bool shading : {true, false}) {
    RenderSettings s;
    s.shading = shading;
    r.setSimdLevel(SimdLevel::Scalar);
    Image ref, img, noSkip;
    FrameStats a = r.render(cam, s, ref);
    for (SimdLevel level : {SimdLevel::Avx2, SimdLevel::Avx512}) {
      r.setSimdLevel(level);
      if (r.simdLevel() != level) continue;
      FrameStats b = r.render(cam, s, img);
      test::ImageDiff d = test::compareImages(ref, img, 2);
      EXPECT_LE(d.maxDiff, 8) << simdLevelName(level) << " shading " << shading;
      EXPECT_LT(d.meanDiff, 0.05) << simdLevelName(level) << " shading " << shading;
      EXPECT_LT(d.badShare, 0.002) << simdLevelName(level) << " shading " << shading;
      if (shading) {
        EXPECT_NEAR(double(b.shaded), double(a.shaded), 0.002 * double(a.shaded)) << simdLevelName(level);
      }
      // The three skipping levels jump only over zero opacity: without skipping, the same image.
      RenderSettings off = s;
      off.emptySpaceSkipping = false;
      FrameStats c = r.render(cam, off, noSkip);
      test::ImageDiff e = test::compareImages(img, noSkip, 2);
      EXPECT_LT(e.badShare, 0.001) << simdLevelName(level) << " shading " << shading;
      EXPECT_LT(e.meanDiff, 0.05) << simdLevelName(level) << " shading " << shading;
      EXPECT_GT(c.samples, 2 * b.samples) << "skipping should save most samples";
    }
  }
}

// uint16 data take the packets too (unsigned unpacking of the gathered voxel pairs), and a
// volume whose tiles do not fill the image, against the scalar march.
TEST(Packets, UnsignedVolumeAndRaggedTiles) {
  auto src = test::headPhantom(37, 45, 29);
  auto vol = std::make_shared<Volume>(Dims{37, 45, 29}, VoxelType::UInt16, src->worldFromVoxel());
  const auto* a = static_cast<const std::int16_t*>(src->data());
  auto* b = vol->dataAs<std::uint16_t>();
  for (std::size_t i = 0; i < std::size_t(37) * 45 * 29; ++i) b[i] = std::uint16_t(a[i] + 1024);
  vol->setRescale(1.0, -1024.0);
  CpuRenderer r(vol, {.threads = 2, .simd = SimdLevel::Scalar});
  r.setTransferFunction(test::ctPhantomTf());
  if (detectSimdLevel() == SimdLevel::Scalar) GTEST_SKIP() << "no AVX2 on this CPU / build";
  const Camera cam = makeViewCamera(ViewSpec{.azimuthDeg = -25, .elevationDeg = 30, .width = 77, .height = 61}, r.geometry());
  for (bool shading : {true, false}) {
    RenderSettings s;
    s.shading = shading;
    r.setSimdLevel(SimdLevel::Scalar);
    Image ref, img;
    r.render(cam, s, ref);
    r.setSimdLevel(SimdLevel::Auto);
    r.render(cam, s, img);
    test::ImageDiff d = test::compareImages(ref, img, 2);
    EXPECT_LE(d.maxDiff, 8) << "shading " << shading;
    EXPECT_LT(d.badShare, 0.003) << "shading " << shading;
  }
}

TEST(Golden, CtAnterior) { checkGolden({"ct_anterior", "ct/invesalius_cranium0051_head_ct_hu.nii.gz", "ct_head_hu.txt", NamedView::Anterior, 0, 0}); }
TEST(Golden, MriAnterior) { checkGolden({"mri_anterior", "mri/colin27_ch2_t1_1mm_head_with_skull.nii.gz", "mri_t1_head_u8.txt", NamedView::Anterior, 0, 0}); }

}  // namespace
}  // namespace ll::render
