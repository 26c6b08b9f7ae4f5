// CPU vs CUDA images from the one kernel (issue 9): the real CT with the CT preset and Phong, and
// a layered MRI (label-aware sampling, disjoint bands), each with and without a lens. Criterion:
// mean absolute difference per channel <= 1/255 and at most 0.5 % of the pixels with a channel
// more than 4/255 off. Without a GPU the parity tests skip and say why; the availability test
// still runs (it checks the no-GPU answer).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "io/png.hpp"
#include "io/volume_io.hpp"
#include "lens/lens_tf.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "render/cuda/cuda_renderer.hpp"
#include "support/test_data.hpp"
#include "transfer/tf_io.hpp"

using namespace ll;
using namespace ll::render;

#define LL_REQUIRE_GPU()                                                           \
  do {                                                                             \
    std::string why_;                                                              \
    if (!cudaAvailable(&why_)) GTEST_SKIP() << "no CUDA GPU, test skipped: " << why_; \
  } while (0)

namespace {

const char* kCt = "ct/invesalius_cranium0051_head_ct_hu.nii.gz";
const char* kT1 = "groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain.nii.gz";
const char* kSeg = "groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_FAST_seg.nii.gz";

struct Diff {
  double mean[4] = {0, 0, 0, 0};  // per channel, in 1/255 units
  double badShare = 0;            // pixels with a channel > 4/255 off
  int maxAbs = 0;
};

Diff compare(const Image& a, const Image& b) {
  Diff d;
  std::size_t bad = 0;
  const std::size_t n = a.pixelCount();
  for (std::size_t i = 0; i < n; ++i) {
    const Rgba8 &p = a.data()[i], &q = b.data()[i];
    const int e[4] = {std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b), std::abs(p.a - q.a)};
    for (int c = 0; c < 4; ++c) d.mean[c] += e[c];
    const int m = std::max({e[0], e[1], e[2], e[3]});
    d.maxAbs = std::max(d.maxAbs, m);
    if (m > 4) ++bad;
  }
  for (double& m : d.mean) m /= double(n);
  d.badShare = double(bad) / double(n);
  return d;
}

// Writes both images (for a look when a GPU ran the test) and checks the criterion.
void expectParity(const Image& cpu, const Image& gpu, const std::string& name, double meanTol = 1.0,
                  double badTol = 0.005) {
  ASSERT_EQ(cpu.width(), gpu.width());
  ASSERT_EQ(cpu.height(), gpu.height());
  auto dir = test::scratchDir();
  io::writePng(cpu, dir / (name + "_cpu.png"));
  io::writePng(gpu, dir / (name + "_cuda.png"));
  Diff d = compare(cpu, gpu);
  std::printf("[parity] %s: mean |d| r=%.3f g=%.3f b=%.3f a=%.3f (1/255), > 4/255: %.3f %%, max %d\n", name.c_str(),
              d.mean[0], d.mean[1], d.mean[2], d.mean[3], 100.0 * d.badShare, d.maxAbs);
  for (int c = 0; c < 4; ++c) EXPECT_LE(d.mean[c], meanTol) << name << " channel " << c;
  EXPECT_LE(d.badShare, badTol) << name;
  // Not a blank frame on both sides (a test that cannot fail is a defect).
  std::size_t lit = 0;
  for (std::size_t i = 0; i < cpu.pixelCount(); ++i) lit += cpu.data()[i].r > 20 ? 1 : 0;
  EXPECT_GT(double(lit) / double(cpu.pixelCount()), 0.05) << name << ": the CPU image is nearly empty";
}

std::shared_ptr<const Volume> loadCt() {
  static std::shared_ptr<const Volume> v = std::make_shared<const Volume>(io::readVolume(test::dataPath(kCt)));
  return v;
}

// A layered volume as the MRI pipeline makes it (DESIGN.md "MRI bands"): FAST labels 1 CSF,
// 2 GM, 3 WM; each tissue's T1 intensities mapped linearly into its 12-bit band.
std::shared_ptr<const Volume> loadLayered() {
  static std::shared_ptr<const Volume> out = [] {
    Volume t1 = io::readVolume(test::dataPath(kT1));
    Volume seg = io::readVolume(test::dataPath(kSeg));
    const std::int64_t n = t1.voxelCount();
    const std::uint16_t lo[4] = {0, 1, 1900, 3020}, hi[4] = {0, 1892, 3013, 4095};
    double mn[4] = {1e30, 1e30, 1e30, 1e30}, mx[4] = {-1e30, -1e30, -1e30, -1e30};
    for (std::int64_t i = 0; i < n; ++i) {
      int l = int(seg.storedAt(i));
      if (l < 1 || l > 3) continue;
      mn[l] = std::min(mn[l], t1.valueAt(i));
      mx[l] = std::max(mx[l], t1.valueAt(i));
    }
    auto v = std::make_shared<Volume>(t1.dims(), VoxelType::UInt16, t1.worldFromVoxel());
    auto* d = v->dataAs<std::uint16_t>();
    for (std::int64_t i = 0; i < n; ++i) {
      int l = int(seg.storedAt(i));
      if (l < 1 || l > 3) {
        d[i] = 0;
        continue;
      }
      double t = mx[l] > mn[l] ? (t1.valueAt(i) - mn[l]) / (mx[l] - mn[l]) : 0.5;
      d[i] = std::uint16_t(std::lround(lo[l] + t * (hi[l] - lo[l])));
    }
    return std::shared_ptr<const Volume>(v);
  }();
  return out;
}

LabelBandsView labelsOf(const TransferFunction& tf) {
  LabelIntervals l = labelIntervalsFrom(tf);
  LabelBandsView v;
  for (int j = 0; j < l.count && j < LabelBandsView::kMax; ++j) {
    v.lo[j] = l.lo[j];
    v.hi[j] = l.hi[j];
  }
  v.count = std::min(l.count, LabelBandsView::kMax);
  return v;
}

Camera cameraFor(const VolumeGeometry& g, NamedView view, double azimuth, int size) {
  ViewSpec v;
  v.view = view;
  v.azimuthDeg = azimuth;
  v.elevationDeg = 15;
  v.width = v.height = size;
  return makeViewCamera(v, g);
}

struct Case {
  std::shared_ptr<const Volume> vol;
  TransferFunction tf;
  GradientMode gradients = GradientMode::Precomputed;
  CudaVolumeStorage storage = CudaVolumeStorage::Linear;
  LensSet lenses;
  LabelBandsView labels;
  RenderSettings settings;
  Camera camera;
};

void runCase(const Case& c, const std::string& name, double meanTol = 1.0, double badTol = 0.005) {
  CpuRendererOptions co;
  co.threads = 2;
  co.gradients = c.gradients;
  CpuRenderer cpu(c.vol, co);
  cpu.setTransferFunction(c.tf);
  cpu.setLenses(c.lenses);
  cpu.setLabelBands(c.labels);
  CudaRendererOptions go;
  go.gradients = c.gradients;
  go.storage = c.storage;
  CudaRenderer gpu(c.vol, go);
  gpu.setTransferFunction(c.tf);
  gpu.setLenses(c.lenses);
  gpu.setLabelBands(c.labels);
  Image a, b;
  FrameStats sa = cpu.render(c.camera, c.settings, a);
  FrameStats sb = gpu.render(c.camera, c.settings, b);
  std::printf("[parity] %s: cpu %.1f ms, cuda kernel %.3f ms (%s), samples cpu %llu cuda %llu\n", name.c_str(), sa.ms,
              sb.ms, gpu.deviceInfo().name.c_str(), (unsigned long long)sa.samples, (unsigned long long)sb.samples);
  expectParity(a, b, name, meanTol, badTol);
  // Same march: the sample counts agree to a rounding of the ray ends.
  EXPECT_NEAR(double(sb.samples), double(sa.samples), 0.01 * double(sa.samples) + 100.0) << name;
}

Case ctCase(GradientMode g) {
  Case c;
  c.vol = loadCt();
  c.tf = resolveUnits(loadTransferFunction("ct-head"), *c.vol);
  c.gradients = g;
  CpuRenderer probe(c.vol, {.threads = 1});
  c.camera = cameraFor(probe.geometry(), NamedView::Anterior, 30, 256);
  return c;
}

}  // namespace

TEST(CudaBackend, AvailabilityIsExplained) {
  std::string why;
  const bool ok = cudaAvailable(&why);
  if (!ok) {
    EXPECT_FALSE(why.empty());
    std::printf("[cuda] no GPU: %s\n", why.c_str());
    auto vol = std::make_shared<Volume>(Dims{4, 4, 4}, VoxelType::UInt8);
    EXPECT_THROW(CudaRenderer r(vol), CudaError);
    CudaDeviceInfo info;
    EXPECT_FALSE(cudaDeviceInfo(0, info));
  } else {
    EXPECT_TRUE(why.empty()) << why;
    CudaDeviceInfo info;
    ASSERT_TRUE(cudaDeviceInfo(0, info, &why)) << why;
    EXPECT_FALSE(info.name.empty());
    EXPECT_GT(info.multiprocessors, 0);
    std::printf("[cuda] %s: sm_%d%d, %d SMs, %.1f GiB, L2 %d MiB, %.0f GB/s\n", info.name.c_str(), info.computeMajor,
                info.computeMinor, info.multiprocessors, double(info.globalMemoryBytes) / double(1 << 30),
                info.l2CacheBytes >> 20, info.memoryBandwidthGBs);
  }
}

// Analytic: a constant cube, no shading, orthographic: every ray through the box composites the
// same samples on both backends, so the images match exactly up to float rounding.
TEST(CudaParity, ConstantCube) {
  LL_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(Dims{32, 32, 32}, VoxelType::UInt8);
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i) {
        const bool in = i >= 4 && i < 28 && j >= 4 && j < 28 && k >= 4 && k < 28;
        v->dataAs<std::uint8_t>()[v->index(i, j, k)] = in ? 100 : 0;
      }
  Case c;
  c.vol = v;
  c.tf.name = "flat";
  c.tf.bands.push_back(Band{"flat", Trapezoid{50, 60, 140, 150, 0.9f, 0.5f, 0.2f, 0.05f}});
  c.settings.shading = false;
  ViewSpec vs;
  vs.projection = Projection::Orthographic;
  vs.width = vs.height = 64;
  CpuRenderer probe(v, {.threads = 1});
  c.camera = makeViewCamera(vs, probe.geometry());
  runCase(c, "constant_cube", 0.05, 0.0);
}

TEST(CudaParity, CtHeadPhongPrecomputedGradients) {
  LL_REQUIRE_GPU();
  LL_REQUIRE_DATA(test::dataPath(kCt));
  runCase(ctCase(GradientMode::Precomputed), "ct_phong_precomputed");
}

TEST(CudaParity, CtHeadPhongOnTheFlyGradients) {
  LL_REQUIRE_GPU();
  LL_REQUIRE_DATA(test::dataPath(kCt));
  runCase(ctCase(GradientMode::OnTheFly), "ct_phong_onthefly");
}

TEST(CudaParity, CtHeadCoarseFrame) {
  LL_REQUIRE_GPU();
  LL_REQUIRE_DATA(test::dataPath(kCt));
  Case c = ctCase(GradientMode::Precomputed);
  c.settings = coarseSettings(c.settings);
  runCase(c, "ct_coarse");
}

TEST(CudaParity, CtHeadWithBoneLens) {
  LL_REQUIRE_GPU();
  LL_REQUIRE_DATA(test::dataPath(kCt));
  Case c = ctCase(GradientMode::Precomputed);
  Lens l;
  l.cx = 128;
  l.cy = 120;
  l.radius = 60;
  l.soft = 6;
  l.band = findBand(c.tf, "bone");
  ASSERT_GE(l.band, 0);
  c.lenses.add(l);
  runCase(c, "ct_lens_bone");
}

TEST(CudaParity, CtHeadTwoLensesFadedContext) {
  LL_REQUIRE_GPU();
  LL_REQUIRE_DATA(test::dataPath(kCt));
  Case c = ctCase(GradientMode::OnTheFly);
  Lens a, b;
  a.cx = 90, a.cy = 110, a.radius = 45, a.band = findBand(c.tf, "muscle"), a.mode = LensMode::Cutaway;
  b.cx = 170, b.cy = 140, b.radius = 40, b.band = findBand(c.tf, "bone"), b.mode = LensMode::XRay;
  b.shape = LensShape::RoundedRect;
  c.lenses.add(a);
  c.lenses.add(b);
  c.lenses.contextFade = 0.6f;
  runCase(c, "ct_two_lenses");
}

TEST(CudaParity, LayeredMriLabelAware) {
  LL_REQUIRE_GPU();
  LL_REQUIRE_DATA(test::dataPath(kT1));
  LL_REQUIRE_DATA(test::dataPath(kSeg));
  Case c;
  c.vol = loadLayered();
  c.tf = resolveUnits(loadTransferFunction("mri-layers"), *c.vol);
  c.labels = labelsOf(c.tf);
  CpuRenderer probe(c.vol, {.threads = 1});
  c.camera = cameraFor(probe.geometry(), NamedView::Left, 20, 192);
  runCase(c, "mri_layers");
}

TEST(CudaParity, LayeredMriWithGreyMatterLens) {
  LL_REQUIRE_GPU();
  LL_REQUIRE_DATA(test::dataPath(kT1));
  LL_REQUIRE_DATA(test::dataPath(kSeg));
  Case c;
  c.vol = loadLayered();
  c.tf = resolveUnits(loadTransferFunction("mri-layers"), *c.vol);
  c.labels = labelsOf(c.tf);
  CpuRenderer probe(c.vol, {.threads = 1});
  c.camera = cameraFor(probe.geometry(), NamedView::Left, 20, 192);
  Lens l;
  l.cx = 96, l.cy = 90, l.radius = 50, l.soft = 5, l.band = findBand(c.tf, "gm");
  ASSERT_GE(l.band, 0);
  c.lenses.add(l);
  runCase(c, "mri_lens_gm");
}

// The texture path filters in hardware (8-bit weights): close to the CPU, not bit-near. The
// bound is looser on purpose; it catches a wrong offset or scale (those are many levels off).
TEST(CudaParity, CtHeadTextureStorageIsClose) {
  LL_REQUIRE_GPU();
  LL_REQUIRE_DATA(test::dataPath(kCt));
  Case c = ctCase(GradientMode::OnTheFly);
  c.storage = CudaVolumeStorage::Texture;
  runCase(c, "ct_texture", 3.0, 0.05);
}
