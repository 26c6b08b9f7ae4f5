// The lens through the CPU renderer (the one kernel): what shows inside, what stays outside,
// and empty-space skipping.
#include <gtest/gtest.h>

#include <cmath>

#include "lens/lens_tf.hpp"
#include "lens_phantoms.hpp"
#include "render/cpu/cpu_renderer.hpp"

using namespace ll;
using namespace ll::render;

namespace {

// Front slab (y > 0, nearer an anterior camera) of band a, back slab of band b, inside a cube.
std::shared_ptr<const Volume> slabs() {
  return test::makePhantom(40, [](int i, int j, int k) {
    if (i < 4 || i > 35 || k < 4 || k > 35 || j < 4 || j > 35) return 0;
    return j >= 20 ? 1000 : 3000;
  });
}

RenderSettings flat() {
  RenderSettings s;
  s.shading = false;
  s.background = {0, 0, 0, 1};
  return s;
}

Camera camFor(const CpuRenderer& r, int size = 64) {
  ViewSpec v;
  v.view = NamedView::Anterior;
  v.projection = Projection::Orthographic;
  v.width = v.height = size;
  return makeViewCamera(v, r.geometry());
}

Lens centreLens(int band, float radius = 14.f, float soft = 0.f) {
  Lens l{.cx = 32, .cy = 32, .radius = radius, .soft = soft, .band = band};
  return l;
}

double maxDiff(const Image& a, const Image& b) {
  int m = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const Rgba8 &p = a.at(x, y), &q = b.at(x, y);
      m = std::max({m, std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b), std::abs(p.a - q.a)});
    }
  return m;
}

}  // namespace

TEST(LensRender, TwoBandPhantomShowsOnlyTheSelectedBandInside) {
  CpuRenderer r(slabs(), {.threads = 2});
  r.setTransferFunction(test::twoBandTf(0.6f, 0.6f));
  Camera cam = camFor(r);
  Image plain, lensA, lensB;
  r.render(cam, flat(), plain);
  // Without a lens the red front slab hides most of the green one.
  EXPECT_GT(plain.at(32, 32).r, 200);
  EXPECT_LT(plain.at(32, 32).g, 10);
  LensSet s;
  s.add(centreLens(1));
  r.setLenses(s);
  r.render(cam, flat(), lensB);
  s.lenses[0].band = 0;
  r.setLenses(s);
  r.render(cam, flat(), lensA);
  int checked = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      float d = std::hypot(float(x) + 0.5f - 32.f, float(y) + 0.5f - 32.f);
      if (d > 13.f) continue;
      // Inside: band b only (green, no red), fully through the 16 mm slab; band a only.
      ASSERT_EQ(lensB.at(x, y).r, 0) << x << "," << y;
      ASSERT_GT(lensB.at(x, y).g, 240) << x << "," << y;
      ASSERT_EQ(lensA.at(x, y).g, 0) << x << "," << y;
      ASSERT_GT(lensA.at(x, y).r, 200) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 400);
}

TEST(LensRender, PixelsOutsideTheLensEqualTheNoLensRender) {
  CpuRenderer r(slabs(), {.threads = 2});
  r.setTransferFunction(test::twoBandTf(0.3f, 0.6f));
  Camera cam = camFor(r);
  for (bool shading : {false, true}) {
    RenderSettings st = flat();
    st.shading = shading;
    Image plain, lens;
    r.setLenses({});
    r.render(cam, st, plain);
    LensSet s;
    s.add(centreLens(1, 12.f, 4.f));
    Lens second = centreLens(0, 6.f, 2.f);
    second.cx = 10;
    second.cy = 50;
    second.mode = LensMode::XRay;
    s.add(second);
    r.setLenses(s);
    r.render(cam, st, lens);
    int same = 0, diffInside = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        float px = float(x) + 0.5f, py = float(y) + 0.5f;
        bool out = std::hypot(px - 32.f, py - 32.f) >= 12.f && std::hypot(px - 10.f, py - 50.f) >= 6.f;
        const Rgba8 &p = plain.at(x, y), &q = lens.at(x, y);
        bool eq = p.r == q.r && p.g == q.g && p.b == q.b && p.a == q.a;
        if (out) {
          ASSERT_TRUE(eq) << x << "," << y << " shading " << shading;
          ++same;
        } else {
          diffInside += !eq;
        }
      }
    EXPECT_GT(same, 3000);
    EXPECT_GT(diffInside, 300);  // the lens does change what is inside
  }
}

TEST(LensRender, CutawayPeelsTheOuterBands) {
  CpuRenderer r(slabs(), {.threads = 2});
  r.setTransferFunction(test::twoBandTf(0.6f, 0.6f));
  LensSet s;
  Lens l = centreLens(1);
  l.mode = LensMode::Cutaway;
  s.add(l);
  r.setLenses(s);
  Image img;
  r.render(camFor(r), flat(), img);
  EXPECT_EQ(img.at(32, 32).r, 0);
  EXPECT_GT(img.at(32, 32).g, 240);
  // Cutaway to the first band removes nothing: the same as no lens.
  s.lenses[0].band = 0;
  r.setLenses(s);
  Image same, plain;
  r.render(camFor(r), flat(), same);
  r.setLenses({});
  r.render(camFor(r), flat(), plain);
  EXPECT_EQ(maxDiff(same, plain), 0);
}

// A brick empty under the (faded-out) context is visible through the lens, and a brick visible
// under the context is empty under the lens: skipping must not change the image either way.
TEST(LensRender, SkippingOnAndOffAgreeWithALens) {
  CpuRenderer r(slabs(), {.threads = 2, .brickSize = 4});
  r.setTransferFunction(test::twoBandTf(0.4f, 0.4f));
  Camera cam = camFor(r);
  for (float fade : {1.f, 0.f, 0.5f})
    for (bool shading : {false, true}) {
      LensSet s;
      s.contextFade = fade;
      s.add(centreLens(1, 14.f, 5.f));
      Lens d = centreLens(0, 9.f);
      d.cx = 48;
      d.depthNear = 0;  // a depth range: both tables reach the ray
      d.depthFar = 1e9f;
      s.add(d);
      r.setLenses(s);
      RenderSettings on = flat(), off = flat();
      on.shading = off.shading = shading;
      off.emptySpaceSkipping = false;
      Image a, b;
      FrameStats sa = r.render(cam, on, a);
      r.render(cam, off, b);
      EXPECT_GT(sa.skippedShare(), 0.05) << "fade " << fade;
      EXPECT_EQ(maxDiff(a, b), 0) << "fade " << fade << " shading " << shading;
      if (fade == 0.f) {
        EXPECT_GT(a.at(32, 32).g, 100);  // seen through the lens although the context is empty
        EXPECT_EQ(a.at(2, 2).a, 255);
        EXPECT_EQ(a.at(5, 32).g + a.at(5, 32).r, 0);  // context faded out
      }
    }
}

TEST(LensTf, BandScalesPerMode) {
  TransferFunction tf = test::layersTf();
  Lens l{.band = 1, .mode = LensMode::Select, .boost = 2.f, .xray = 0.25f};
  EXPECT_EQ(lensBandScale(tf, l), (std::vector<float>{0.f, 2.f, 0.f}));
  l.mode = LensMode::Cutaway;
  EXPECT_EQ(lensBandScale(tf, l), (std::vector<float>{0.f, 2.f, 1.f}));
  l.mode = LensMode::XRay;
  EXPECT_EQ(lensBandScale(tf, l), (std::vector<float>{0.25f, 2.f, 0.25f}));
  TransferFunction in = lensTransferFunction(tf, Lens{.band = 2});
  ASSERT_EQ(in.bands.size(), 1u);
  EXPECT_EQ(in.bands[0].name, "wm");
  EXPECT_EQ(findBand(tf, "GM"), 1);
  EXPECT_EQ(findBand(tf, "2"), 2);
  EXPECT_EQ(findBand(tf, "3"), -1);
  EXPECT_EQ(findBand(tf, "bone"), -1);
}
