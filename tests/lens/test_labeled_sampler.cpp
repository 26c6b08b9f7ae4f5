// Label-aware sampling: a CSF|WM two-label phantom has no GM anywhere, so no sample may be
// classified as GM (plain trilinear paints a false GM shell: the test checks that too, so it
// can fail).
#include <gtest/gtest.h>

#include <cmath>

#include "lens/lens_tf.hpp"
#include "lens_phantoms.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "render/kernel/labeled_sampler.hpp"

using namespace ll;
using namespace ll::render;

namespace {

// CSF (1000) in the left half, WM (3500) in the right half of a ball; background 0.
std::shared_ptr<const Volume> csfWm() {
  return test::makePhantom(40, [](int i, int j, int k) {
    double x = i - 19.5, y = j - 19.5, z = k - 19.5;
    if (x * x + y * y + z * z > 15.0 * 15.0) return 0;
    return i < 20 ? 1000 : 3500;
  });
}

LabelBandsView bandsOf(const TransferFunction& tf) {
  LabelIntervals l = labelIntervalsFrom(tf);
  LabelBandsView v;
  for (int j = 0; j < l.count; ++j) {
    v.lo[j] = l.lo[j];
    v.hi[j] = l.hi[j];
  }
  v.count = l.count;
  return v;
}

}  // namespace

TEST(LabeledSampler, ValuesStayInTheirVoxelsBands) {
  auto vol = csfWm();
  auto view = vol->viewAs<std::uint16_t>();
  TrilinearSampler<std::uint16_t> base{view.data, GridShape{40, 40, 40}, 1.f, 0.f, {}};
  LabeledSampler<std::uint16_t, TrilinearSampler<std::uint16_t>> s{base, bandsOf(test::layersTf())};
  int gmPlain = 0, gmLabeled = 0, n = 0;
  for (int i = 0; i <= 2000; ++i)
    for (float yz : {19.5f, 12.3f, 27.9f}) {
      // Across the CSF|WM border (x = 19.5) and the WM|background and CSF|background borders.
      Vec3f p{39.f * float(i) / 2000.f, yz, 19.5f + 0.37f * (yz - 19.5f)};
      float a = base.sample(p), b = s.sample(p);
      gmPlain += a >= 1900.f && a <= 3013.f;
      gmLabeled += b >= 1900.f && b <= 3013.f;
      // The label-aware value is one of the tissues (or background), each value in its band.
      ASSERT_TRUE(std::fabs(b) < 0.01f || std::fabs(b - 1000.f) < 0.01f || std::fabs(b - 3500.f) < 0.01f) << p.x << " " << b;
      ++n;
    }
  EXPECT_EQ(gmLabeled, 0);
  EXPECT_GT(gmPlain, 20);  // the false GM shell the plain sampler makes
  // Voxel centres keep their own value; inside one tissue it is plain trilinear.
  EXPECT_NEAR(s.sample(Vec3f{10.f, 19.f, 19.f}), 1000.f, 0.01f);
  EXPECT_NEAR(s.sample(Vec3f{25.f, 20.f, 21.f}), 3500.f, 0.01f);
  EXPECT_NEAR(s.sample(Vec3f{19.f, 19.f, 19.f}), 1000.f, 0.01f);
  EXPECT_NEAR(s.sample(Vec3f{20.f, 19.f, 19.f}), 3500.f, 0.01f);
  // The border sits half-way between the voxel centres.
  EXPECT_NEAR(s.sample(Vec3f{19.45f, 19.f, 19.f}), 1000.f, 0.01f);
  EXPECT_NEAR(s.sample(Vec3f{19.55f, 19.f, 19.f}), 3500.f, 0.01f);
}

// The whole renderer, GM alone visible: the label-aware image is empty, the trilinear one is not.
TEST(LabeledSampler, CsfWmPhantomRendersNoGm) {
  CpuRenderer r(csfWm(), {.threads = 2});
  r.setTransferFunction(test::layersTf(0.f, 0.5f, 0.f));
  ViewSpec v;
  v.width = v.height = 64;
  for (NamedView nv : {NamedView::Anterior, NamedView::Superior, NamedView::Left}) {
    v.view = nv;
    Camera cam = makeViewCamera(v, r.geometry());
    RenderSettings st;
    st.background = {0, 0, 0, 0};
    Image labeled, plain;
    r.setLabelBands(bandsOf(test::layersTf()));
    r.render(cam, st, labeled);
    r.setLabelBands({});
    r.render(cam, st, plain);
    int gmPixels = 0, plainGm = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        gmPixels += labeled.at(x, y).a > 0;
        plainGm += plain.at(x, y).a > 0;
      }
    EXPECT_EQ(gmPixels, 0) << "view " << int(nv);
    EXPECT_GT(plainGm, 200) << "view " << int(nv);
  }
}

// With every band visible, label-aware skipping on and off agree (the sampled value stays inside
// the brick's min-max range) and through a lens too.
TEST(LabeledSampler, SkippingAgreesWithLabelsAndLens) {
  CpuRenderer r(csfWm(), {.threads = 2, .brickSize = 4});
  r.setTransferFunction(test::layersTf(0.2f, 0.3f, 0.4f));
  r.setLabelBands(bandsOf(test::layersTf()));
  LensSet s;
  Lens l{.cx = 30, .cy = 34, .radius = 15, .soft = 4, .band = 2};
  s.add(l);
  r.setLenses(s);
  ViewSpec v;
  v.width = v.height = 64;
  Camera cam = makeViewCamera(v, r.geometry());
  RenderSettings on, off;
  off.emptySpaceSkipping = false;
  Image a, b;
  FrameStats st = r.render(cam, on, a);
  r.render(cam, off, b);
  EXPECT_GT(st.skippedShare(), 0.05);
  int m = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const Rgba8 &p = a.at(x, y), &q = b.at(x, y);
      m = std::max({m, std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b), std::abs(p.a - q.a)});
    }
  EXPECT_EQ(m, 0);
}
