// The lens ring of `layerlens figures`: only pixels 0.5..2.5 px outside each window change.
#include <gtest/gtest.h>

#include <cmath>

#include "lens/lens_outline.hpp"

using namespace ll;

TEST(LensOutline, RingJustOutsideTheWindowOnly) {
  const Rgba8 bg{1, 2, 3, 255};
  Image img(64, 48, bg);
  LensSet s;
  Lens l;
  l.cx = 30.f, l.cy = 20.f, l.radius = 10.f;
  s.add(l);
  drawLensOutline(img, s);
  const Rgba8 ring{250, 210, 60, 255};
  int changed = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const float d = std::hypot(float(x) + 0.5f - 30.f, float(y) + 0.5f - 20.f) - 10.f;
      const bool inRing = d >= 0.5f && d < 2.5f;
      EXPECT_EQ(img.at(x, y), inRing ? ring : bg) << x << "," << y;
      changed += inRing;
    }
  // About the ring's area: pi * (12.5^2 - 10.5^2) = 144.5 pixels.
  EXPECT_NEAR(changed, 144.5, 12.0);
}

TEST(LensOutline, ClippedAtTheBorderAndOnePerLens) {
  Image img(20, 20, Rgba8{0, 0, 0, 255});
  LensSet s;
  Lens a;
  a.cx = 0.f, a.cy = 0.f, a.radius = 5.f;  // mostly outside the image
  Lens b = a;
  b.cx = 15.f, b.cy = 15.f, b.radius = 2.f;
  b.shape = LensShape::RoundedRect;
  b.corner = 0.f;
  s.add(a);
  s.add(b);
  LensOutlineStyle st;
  st.colour = Rgba8{9, 9, 9, 9};
  drawLensOutline(img, s, st);
  EXPECT_EQ(img.at(6, 0), st.colour);                // 6.5 px from the first centre: 1.5 outside
  EXPECT_EQ(img.at(2, 2), (Rgba8{0, 0, 0, 255}));    // inside the first window
  EXPECT_EQ(img.at(17, 15), st.colour);              // 2.5 px from the square's centre: 0.5 outside its edge
  EXPECT_EQ(img.at(16, 15), (Rgba8{0, 0, 0, 255}));  // inside the square
  EXPECT_EQ(img.at(19, 19), (Rgba8{0, 0, 0, 255}));  // beyond 2.5 px
}

TEST(LensOutline, LensesFarOffTheImageOrNotFiniteDrawNothing) {
  const Rgba8 bg{5, 5, 5, 255};
  Image img(16, 16, bg);
  LensSet s;
  Lens far;
  far.cx = 1e30f, far.cy = -1e30f, far.radius = 3.f;
  Lens nan = far;
  nan.cx = std::nanf("");
  s.add(far);
  s.add(nan);
  drawLensOutline(img, s);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) EXPECT_EQ(img.at(x, y), bg);
}
