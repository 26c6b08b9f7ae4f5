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

TEST(Golden, CtAnterior) { checkGolden({"ct_anterior", "ct/invesalius_cranium0051_head_ct_hu.nii.gz", "ct_head_hu.txt", NamedView::Anterior, 0, 0}); }
TEST(Golden, MriAnterior) { checkGolden({"mri_anterior", "mri/colin27_ch2_t1_1mm_head_with_skull.nii.gz", "mri_t1_head_u8.txt", NamedView::Anterior, 0, 0}); }

}  // namespace
}  // namespace ll::render
