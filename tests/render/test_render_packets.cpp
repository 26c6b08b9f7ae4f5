// The ray packets (AVX2 / AVX-512, render/cpu/packet_march.hpp) against the scalar march for
// every mode they take: lenses (circle, rounded rectangle, soft border, depth range, several
// lenses, select / cutaway / x-ray, context fade), label-aware sampling of a layered MRI,
// pre-integrated tables, and each voxel type. Both run lanes.hpp's per-sample math and take the
// same sample positions, so the images agree up to float order and the binary16 tables: the
// bounds are those of Packets.AgreeWithScalarOnTheCt. Each case writes both images to the
// scratch folder (<case>_scalar.png, <case>_<isa>.png) to look at side by side.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "../faults/shell_phantom.hpp"
#include "io/png.hpp"
#include "io/volume_io.hpp"
#include "phantoms.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "support/test_data.hpp"
#include "transfer/tf_io.hpp"

namespace ll::render {
namespace {

// Renders `s` with the scalar march and with each SIMD level the CPU has; checks the bounds.
// Returns the number of SIMD levels compared (0: none on this CPU).
// The test's scratch folder, made once (scratchDir() empties it on every call).
const std::filesystem::path& scratch() {
  static std::string test;
  static std::filesystem::path dir;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string now = std::string(info->test_suite_name()) + "." + info->name();
  if (now != test) {
    test = now;
    dir = test::scratchDir();
  }
  return dir;
}

int expectPacketsAgree(CpuRenderer& r, const Camera& cam, const RenderSettings& s, const std::string& name,
                       double maxBad = 0.002, double maxMean = 0.05) {
  r.setSimdLevel(SimdLevel::Scalar);
  Image ref, img;
  const FrameStats a = r.render(cam, s, ref);
  io::writePng(ref, scratch() / (name + "_scalar.png"));
  int compared = 0;
  for (SimdLevel level : {SimdLevel::Avx2, SimdLevel::Avx512}) {
    r.setSimdLevel(level);
    if (r.simdLevel() != level) continue;
    ++compared;
    const FrameStats b = r.render(cam, s, img);
    io::writePng(img, scratch() / (name + "_" + simdLevelName(level) + ".png"));
    test::ImageDiff d = test::compareImages(ref, img, 2);
    EXPECT_LE(d.maxDiff, 8) << name << " " << simdLevelName(level);
    EXPECT_LT(d.meanDiff, maxMean) << name << " " << simdLevelName(level);
    EXPECT_LT(d.badShare, maxBad) << name << " " << simdLevelName(level);
    if (s.shading) {
      EXPECT_NEAR(double(b.shaded), double(a.shaded), 0.003 * double(a.shaded) + 16) << name << " " << simdLevelName(level);
    }
    // Every pixel's ray once, all of them in packets (lens frames march the rays that need
    // per-sample lens work in a second pass: none is lost or counted twice).
    EXPECT_EQ(b.rays, a.rays) << name << " " << simdLevelName(level);
    EXPECT_EQ(b.packetRays, b.rays) << name << " " << simdLevelName(level);
  }
  r.setSimdLevel(SimdLevel::Auto);
  return compared;
}

// Not a blank frame: some pixels brighter than the background.
std::size_t litPixels(const Image& img) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < img.pixelCount(); ++i) n += img.data()[i].r > 40 ? 1 : 0;
  return n;
}

std::shared_ptr<const Volume> loadCt() {
  return std::make_shared<const Volume>(io::readVolume(test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz")));
}

// A circular lens on TF band `band` (select mode), with a soft border of `soft` pixels.
Lens circleLens(float cx, float cy, float radius, int band, float soft = 0.f) {
  Lens l;
  l.cx = cx;
  l.cy = cy;
  l.radius = radius;
  l.soft = soft;
  l.band = band;
  return l;
}

// The real CT's lens view: anterior, turned 35 / 15 degrees, 192 x 160.
Camera ctLensCamera(const CpuRenderer& r) {
  const ViewSpec v{
      .view = NamedView::Anterior, .azimuthDeg = 35, .elevationDeg = 15, .width = 192, .height = 160};
  return makeViewCamera(v, r.geometry());
}

TransferFunction ctTf() {
  std::filesystem::path tf = std::filesystem::path(LAYERLENS_VTK_TF) / "ct_head_hu.txt";
  if (!std::filesystem::exists(tf)) tf = test::dataRoot() / ".." / "baselines" / "vtk" / "tf" / "ct_head_hu.txt";
  return loadTransferFunction(tf.string());
}

TEST(Packets, LensModesAgreeWithScalarOnTheCt) {
  LL_REQUIRE_DATA(test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz"));
  CpuRenderer r(loadCt(), {.threads = 2});
  r.setTransferFunction(ctTf());
  if (detectSimdLevel() == SimdLevel::Scalar) GTEST_SKIP() << "no AVX2 on this CPU / build: no packets to compare";
  const Camera cam = ctLensCamera(r);
  // Band 1 is the bone of ct_head_hu.txt, band 0 the skin.
  const Lens bone = circleLens(96, 70, 40, 1);
  struct Case {
    const char* name;
    LensSet set;
  };
  std::vector<Case> cases;
  {
    LensSet s;
    s.add(bone);
    cases.push_back({"lens_circle_select", s});
  }
  {
    LensSet s;
    Lens l = bone;
    l.shape = LensShape::RoundedRect;
    l.aspect = 0.6f;
    l.corner = 10;
    l.soft = 12;
    l.mode = LensMode::Cutaway;
    l.band = 1;
    s.add(l);
    cases.push_back({"lens_rect_soft_cutaway", s});
  }
  {
    // A depth slab through the middle of the head (view depth from the eye).
    LensSet s;
    Lens l = bone;
    l.mode = LensMode::XRay;
    l.band = 1;
    const VolumeGeometry& g = r.geometry();
    const Vec3 centre = g.worldFromVoxel.transformPoint(Vec3(0.5 * (g.nx - 1), 0.5 * (g.ny - 1), 0.5 * (g.nz - 1)));
    const float d = float(dot(centre - Vec3(cam.position), Vec3(cam.forward)));
    l.depthNear = d - 30.f;
    l.depthFar = d + 20.f;
    s.add(l);
    cases.push_back({"lens_xray_depth", s});
  }
  {
    // Two overlapping lenses (the later on top) and a third elsewhere, the context faded.
    LensSet s;
    Lens a = bone, b = bone, c = bone;
    a.cx = 80;
    b.cx = 115;
    b.band = 0;
    b.soft = 8;
    c.cx = 150;
    c.cy = 120;
    c.radius = 25;
    c.mode = LensMode::Cutaway;
    s.add(a);
    s.add(b);
    s.add(c);
    s.contextFade = 0.4f;
    cases.push_back({"lens_three_faded", s});
  }
  for (const Case& c : cases) {
    r.setLenses(c.set);
    for (bool shading : {true, false}) {
      RenderSettings s;
      s.shading = shading;
      const std::string name = std::string(c.name) + (shading ? "" : "_unshaded");
      expectPacketsAgree(r, cam, s, name);
    }
  }
  // The lens changes the image (the packets did not ignore it).
  Image plain, lens;
  r.setLenses(LensSet{});
  r.render(cam, RenderSettings{}, plain);
  r.setLenses(cases[0].set);
  r.render(cam, RenderSettings{}, lens);
  EXPECT_GT(test::compareImages(plain, lens, 8).badShare, 0.02);
}

TEST(Packets, PreintegratedAgreesWithScalarOnTheCt) {
  LL_REQUIRE_DATA(test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz"));
  CpuRenderer r(loadCt(), {.threads = 2});
  r.setTransferFunction(ctTf());
  if (detectSimdLevel() == SimdLevel::Scalar) GTEST_SKIP() << "no AVX2 on this CPU / build: no packets to compare";
  ViewSpec v{.view = NamedView::Anterior, .azimuthDeg = -20, .elevationDeg = 10, .width = 160, .height = 128};
  const Camera cam = makeViewCamera(v, r.geometry());
  for (bool shading : {true, false}) {
    RenderSettings s;
    s.shading = shading;
    s.preintegrated = true;
    expectPacketsAgree(r, cam, s, shading ? "preint" : "preint_unshaded");
  }
}

// A layered MRI made from the shared MNI152 FAST segmentation (SOURCES.md): each tissue's T1
// intensities mapped linearly into its band (CSF [1, 1892], GM [1900, 3013], WM [3020, 4095]),
// as `layerlens mri` does, background 0.
std::shared_ptr<const Volume> layeredMni() {
  const auto seg = io::readVolume(test::dataPath("groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_FAST_seg.nii.gz"));
  const auto t1 = io::readVolume(test::dataPath("groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain.nii.gz"));
  const Dims d = seg.dims();
  auto out = std::make_shared<Volume>(d, VoxelType::UInt16, seg.worldFromVoxel());
  const std::size_t n = std::size_t(seg.voxelCount());
  const float lo[3] = {1, 1900, 3020}, hi[3] = {1892, 3013, 4095};
  double mn[4] = {1e30, 1e30, 1e30, 1e30}, mx[4] = {-1e30, -1e30, -1e30, -1e30};
  auto labelAt = [&](std::size_t i) { return int(seg.valueAt(std::int64_t(i)) + 0.5); };
  for (std::size_t i = 0; i < n; ++i) {
    const int l = labelAt(i);
    if (l < 1 || l > 3) continue;
    mn[l] = std::min(mn[l], t1.valueAt(std::int64_t(i)));
    mx[l] = std::max(mx[l], t1.valueAt(std::int64_t(i)));
  }
  auto* o = out->dataAs<std::uint16_t>();
  for (std::size_t i = 0; i < n; ++i) {
    const int l = labelAt(i);
    if (l < 1 || l > 3) {
      o[i] = 0;
      continue;
    }
    const double u = mx[l] > mn[l] ? (t1.valueAt(std::int64_t(i)) - mn[l]) / (mx[l] - mn[l]) : 0.5;
    o[i] = std::uint16_t(std::lround(lo[l - 1] + u * (hi[l - 1] - lo[l - 1])));
  }
  return out;
}

TransferFunction layersTf() {
  TransferFunction tf;
  tf.name = "layers";
  tf.mode = TfMode::Disjoint;
  tf.bands.push_back({"csf", Trapezoid{1, 1, 1892, 1892, 0.3f, 0.5f, 1.f, 0.02f}});
  tf.bands.push_back({"gm", Trapezoid{1900, 1900, 3013, 3013, 1.f, 0.5f, 0.4f, 0.05f}});
  tf.bands.push_back({"wm", Trapezoid{3020, 3020, 4095, 4095, 1.f, 1.f, 0.9f, 0.6f}});
  return tf;
}

LabelBandsView layerBands() {
  LabelBandsView b;
  const float lo[3] = {1, 1900, 3020}, hi[3] = {1892, 3013, 4095};
  for (int j = 0; j < 3; ++j) {
    b.lo[j] = lo[j];
    b.hi[j] = hi[j];
  }
  b.count = 3;
  return b;
}

TEST(Packets, LabelAwareAgreesWithScalarOnALayeredMri) {
  LL_REQUIRE_DATA(test::dataPath("groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_FAST_seg.nii.gz"));
  LL_REQUIRE_DATA(test::dataPath("groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain.nii.gz"));
  CpuRenderer r(layeredMni(), {.threads = 2});
  r.setTransferFunction(layersTf());
  r.setLabelBands(layerBands());
  if (detectSimdLevel() == SimdLevel::Scalar) GTEST_SKIP() << "no AVX2 on this CPU / build: no packets to compare";
  ViewSpec v{.view = NamedView::Left, .azimuthDeg = 20, .elevationDeg = 15, .width = 160, .height = 128};
  const Camera cam = makeViewCamera(v, r.geometry());
  for (bool shading : {true, false}) {
    RenderSettings s;
    s.shading = shading;
    expectPacketsAgree(r, cam, s, shading ? "labels" : "labels_unshaded");
  }
  // With a GM lens (cutaway of the outer bands), label-aware.
  Lens gm = circleLens(80, 64, 35, 1, 6);
  gm.mode = LensMode::Cutaway;
  LensSet set;
  set.add(gm);
  r.setLenses(set);
  expectPacketsAgree(r, cam, RenderSettings{}, "labels_gm_lens");
  Image img;
  r.render(cam, RenderSettings{}, img);
  EXPECT_GT(litPixels(img), img.pixelCount() / 10);
}

// Label-aware frames read each corner's label from its gradient record (GradientGridView::
// labelBits), written for the bands of the frame; new bands re-write them. On a banded phantom
// (CSF, WM and GM shells: the CSF | WM border is where the label rule matters), first the three
// bands, then one band over all three tissues (the plain trilinear value, its false GM shell
// included): packets and scalar agree with each, and the two give different pictures, so stale
// labels would show as a disagreement.
TEST(Packets, LabelAwareFollowsNewBandsOnAPhantom) {
  if (detectSimdLevel() == SimdLevel::Scalar) GTEST_SKIP() << "no AVX2 on this CPU / build: no packets to compare";
  CpuRenderer r(std::make_shared<const Volume>(test::shellVolume(64, {0.9, 0.7, 0.45}, {0, 1000, 3500, 2500})),
                {.threads = 2});
  r.setTransferFunction(layersTf());
  r.setLabelBands(layerBands());
  ViewSpec v{.view = NamedView::Left, .azimuthDeg = 20, .elevationDeg = 15, .width = 128, .height = 128};
  const Camera cam = makeViewCamera(v, r.geometry());
  const RenderSettings shaded;  // shaded: the frames read the records
  EXPECT_GT(expectPacketsAgree(r, cam, shaded, "three_bands"), 0);
  Image three, one;
  r.render(cam, shaded, three);
  LabelBandsView all;
  all.lo[0] = 1;
  all.hi[0] = 4095;
  all.count = 1;
  r.setLabelBands(all);
  expectPacketsAgree(r, cam, shaded, "one_band");
  r.render(cam, shaded, one);
  EXPECT_GT(test::compareImages(three, one, 2).badShare, 0.01) << "the false GM shell of the CSF | WM border";
  r.setLabelBands(layerBands());  // and back
  expectPacketsAgree(r, cam, shaded, "three_bands_again");
}

// Each voxel type the packets take, on the head phantom: the same values stored as uint8,
// int16, uint16 and float32 (with a rescale where the type needs one), shaded and unshaded.
TEST(Packets, EveryVoxelTypeAgreesWithScalar) {
  if (detectSimdLevel() == SimdLevel::Scalar) GTEST_SKIP() << "no AVX2 on this CPU / build";
  const int nx = 37, ny = 45, nz = 29;
  auto src = test::headPhantom(nx, ny, nz);
  const auto* a = static_cast<const std::int16_t*>(src->data());
  const std::size_t n = std::size_t(nx) * ny * nz;
  const Camera camProto = makeViewCamera(ViewSpec{.azimuthDeg = -25, .elevationDeg = 30, .width = 77, .height = 61},
                                         VolumeGeometry{src->worldFromVoxel(), nx, ny, nz});
  for (VoxelType type : {VoxelType::UInt8, VoxelType::Int16, VoxelType::UInt16, VoxelType::Float32}) {
    auto vol = std::make_shared<Volume>(Dims{nx, ny, nz}, type, src->worldFromVoxel());
    for (std::size_t i = 0; i < n; ++i) {
      const int hu = a[i];
      switch (type) {
        case VoxelType::UInt8: vol->dataAs<std::uint8_t>()[i] = std::uint8_t(std::clamp((hu + 1024) / 16, 0, 255)); break;
        case VoxelType::Int16: vol->dataAs<std::int16_t>()[i] = std::int16_t(hu); break;
        case VoxelType::UInt16: vol->dataAs<std::uint16_t>()[i] = std::uint16_t(hu + 1024); break;
        case VoxelType::Float32: vol->dataAs<float>()[i] = float(hu) + 0.25f; break;
        default: break;
      }
    }
    if (type == VoxelType::UInt8) vol->setRescale(16.0, -1024.0);
    if (type == VoxelType::UInt16) vol->setRescale(1.0, -1024.0);
    CpuRenderer r(vol, {.threads = 2});
    r.setTransferFunction(test::ctPhantomTf());
    for (bool shading : {true, false}) {
      RenderSettings s;
      s.shading = shading;
      const std::string name = "type_" + std::string(voxelTypeName(type)) + (shading ? "" : "_unshaded");
      EXPECT_GT(expectPacketsAgree(r, camProto, s, name, 0.003, 0.2), 0);
    }
    // Gradients on the fly (no gradient grid): fieldGradientLane on gathered voxels, the
    // scalar march's TrilinearSampler::gradient.
    CpuRenderer otf(vol, {.threads = 2, .gradients = GradientMode::OnTheFly});
    otf.setTransferFunction(test::ctPhantomTf());
    EXPECT_GT(expectPacketsAgree(otf, camProto, RenderSettings{}, "type_" + std::string(voxelTypeName(type)) + "_onthefly",
                                 0.003, 0.2),
              0);
  }
}

// Gradients on the fly on the real CT (a big volume's frames within its memory budget, and the
// first frames before its grid is built): plain, pre-integrated, with a bone lens; the image
// close to the one from the precomputed grid.
TEST(Packets, OnTheFlyGradientsAgreeWithScalarOnTheCt) {
  LL_REQUIRE_DATA(test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz"));
  if (detectSimdLevel() == SimdLevel::Scalar) GTEST_SKIP() << "no AVX2 on this CPU / build";
  auto ct = loadCt();
  CpuRenderer r(ct, {.threads = 2, .gradients = GradientMode::OnTheFly});
  r.setTransferFunction(ctTf());
  const Camera cam = ctLensCamera(r);
  EXPECT_GT(expectPacketsAgree(r, cam, RenderSettings{}, "ct_onthefly"), 0);
  RenderSettings pre;
  pre.preintegrated = true;
  expectPacketsAgree(r, cam, pre, "ct_onthefly_preint");
  Image otf, grid;
  r.render(cam, RenderSettings{}, otf);
  CpuRenderer g(ct, {.threads = 2});
  g.setTransferFunction(ctTf());
  g.render(cam, RenderSettings{}, grid);
  EXPECT_LT(test::compareImages(otf, grid, 8).badShare, 0.01);  // (the grid's int16 quantization)
  LensSet set;
  set.add(circleLens(96, 70, 40, 1));
  r.setLenses(set);
  expectPacketsAgree(r, cam, RenderSettings{}, "ct_onthefly_bone_lens");
}

// Clip planes (the viewer's, `render --clip`): the packets clip each ray with the kernel's
// clipToBoxLane, as the scalar march does, so clipped frames stay on the fast path. One plane
// through the centre, then three, then three with a lens; every ray in packets, and the cut
// shows (the clipped frame is not the whole head).
void expectClippedFramesAgree(CpuRenderer& r, const Camera& cam, const std::string& prefix) {
  Vec3 c;
  double radius;
  volumeSphere(r.geometry(), c, radius);
  RenderSettings whole, one, three;
  one.clip.planes[0] = ClipPlane{Vec3f{0.f, -1.f, 0.f}, float(-c.y)};  // keeps y <= the centre's
  one.clip.count = 1;
  three = one;
  three.clip.planes[1] = ClipPlane{Vec3f{0.6f, 0.f, 0.8f}, float(0.6 * c.x + 0.8 * c.z - 0.3 * radius)};
  three.clip.planes[2] = ClipPlane{Vec3f{0.f, 0.f, -1.f}, float(-c.z - 0.4 * radius)};
  three.clip.count = 3;
  Image full, cut;
  r.render(cam, whole, full);
  for (const auto& [name, s] : {std::pair{"one", one}, std::pair{"three", three}}) {
    EXPECT_GT(expectPacketsAgree(r, cam, s, prefix + "_clip_" + name), 0);
    const FrameStats st = r.render(cam, s, cut);
    EXPECT_EQ(st.packetRays, st.rays) << name << ": every ray in packets";
    EXPECT_GT(test::compareImages(full, cut, 8).badShare, 0.05) << name << ": the cut shows";
  }
  LensSet lenses;
  lenses.add(circleLens(0.5f * float(cam.width), 0.45f * float(cam.height), 0.25f * float(cam.height), 1, 4));
  r.setLenses(lenses);
  EXPECT_GT(expectPacketsAgree(r, cam, three, prefix + "_clip_three_lens"), 0);
  r.setLenses(LensSet{});
}

TEST(Packets, ClipPlanesAgreeWithScalar) {
  if (detectSimdLevel() == SimdLevel::Scalar) GTEST_SKIP() << "no AVX2 on this CPU / build";
  CpuRenderer r(test::headPhantom(48, 56, 40), {.threads = 2});
  r.setTransferFunction(test::ctPhantomTf());
  const Camera cam =
      makeViewCamera(ViewSpec{.azimuthDeg = 30, .elevationDeg = 20, .width = 96, .height = 80}, r.geometry());
  expectClippedFramesAgree(r, cam, "phantom");
}

TEST(Packets, ClipPlanesAgreeWithScalarOnTheCt) {
  LL_REQUIRE_DATA(test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz"));
  if (detectSimdLevel() == SimdLevel::Scalar) GTEST_SKIP() << "no AVX2 on this CPU / build";
  CpuRenderer r(loadCt(), {.threads = 2});
  r.setTransferFunction(ctTf());
  expectClippedFramesAgree(r, ctLensCamera(r), "ct");
}

// The compact 4-byte gradients (GradientStorage::Compact, big volumes' storage): the packets
// gather and decode them with the scalar march's trilinearCompactLane. On the head phantom in
// int16 and float32 (plain, lens, pre-integrated) and on the real CT.
TEST(Packets, CompactGradientsAgreeWithScalar) {
  if (detectSimdLevel() == SimdLevel::Scalar) GTEST_SKIP() << "no AVX2 on this CPU / build";
  const int nx = 41, ny = 47, nz = 33;
  auto src = test::headPhantom(nx, ny, nz);
  auto flt = std::make_shared<Volume>(Dims{nx, ny, nz}, VoxelType::Float32, src->worldFromVoxel());
  for (std::int64_t i = 0; i < src->voxelCount(); ++i) flt->dataAs<float>()[i] = float(src->storedAt(i)) + 0.25f;
  const Lens bone = circleLens(40, 30, 18, 1, 4);
  LensSet lenses;
  lenses.add(bone);
  for (std::shared_ptr<const Volume> vol : {src, std::shared_ptr<const Volume>(flt)}) {
    CpuRenderer r(vol, {.threads = 2, .gradientStorage = GradientStorage::Compact});
    ASSERT_EQ(r.gradientStorage(), GradientStorage::Compact);
    r.setTransferFunction(test::ctPhantomTf());
    const Camera cam =
        makeViewCamera(ViewSpec{.azimuthDeg = 30, .elevationDeg = 20, .width = 81, .height = 63}, r.geometry());
    const std::string type(voxelTypeName(vol->type()));
    EXPECT_GT(expectPacketsAgree(r, cam, RenderSettings{}, "compact_" + type, 0.003, 0.2), 0);
    EXPECT_TRUE(r.gradientsReady());
    RenderSettings pre;
    pre.preintegrated = true;
    expectPacketsAgree(r, cam, pre, "compact_preint_" + type, 0.003, 0.2);
    r.setLenses(lenses);
    expectPacketsAgree(r, cam, RenderSettings{}, "compact_lens_" + type, 0.003, 0.2);
    Image img;
    r.render(cam, RenderSettings{}, img);
    EXPECT_GT(litPixels(img), img.pixelCount() / 10);
  }
}

TEST(Packets, CompactGradientsAgreeWithScalarOnTheCt) {
  LL_REQUIRE_DATA(test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz"));
  if (detectSimdLevel() == SimdLevel::Scalar) GTEST_SKIP() << "no AVX2 on this CPU / build";
  CpuRenderer r(loadCt(), {.threads = 2, .gradientStorage = GradientStorage::Compact});
  r.setTransferFunction(ctTf());
  const Camera cam = ctLensCamera(r);
  EXPECT_GT(expectPacketsAgree(r, cam, RenderSettings{}, "ct_compact"), 0);
  const Lens bone = circleLens(96, 70, 40, 1);
  LensSet set;
  set.add(bone);
  r.setLenses(set);
  expectPacketsAgree(r, cam, RenderSettings{}, "ct_compact_bone_lens");
  Image img;
  r.render(cam, RenderSettings{}, img);
  EXPECT_GT(litPixels(img), img.pixelCount() / 10);
}

}  // namespace
}  // namespace ll::render
