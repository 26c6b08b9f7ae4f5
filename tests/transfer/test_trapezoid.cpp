// Trapezoid evaluation: DESIGN.md "The paper, made precise" (smoothstep ramps, Eq. 2 and Eq. 4).
#include <gtest/gtest.h>

#include <cmath>

#include "transfer/tf_io.hpp"
#include "transfer/transfer_function.hpp"
#include "transfer/trapezoid.hpp"

namespace ll {
namespace {

Trapezoid band(float b0, float b1, float b2, float b3, float r, float g, float b, float a) {
  return Trapezoid{b0, b1, b2, b3, r, g, b, a};
}

TEST(Trapezoid, ExactAtCornersAndPlateau) {
  Trapezoid t = band(100, 200, 300, 500, 0.2f, 0.4f, 0.6f, 0.5f);
  EXPECT_EQ(trapezoidWeight(t, 99.9f), 0.f);
  EXPECT_EQ(trapezoidWeight(t, 100), 0.f);
  EXPECT_EQ(trapezoidWeight(t, 200), 1.f);
  EXPECT_EQ(trapezoidWeight(t, 250), 1.f);
  EXPECT_EQ(trapezoidWeight(t, 300), 1.f);
  EXPECT_EQ(trapezoidWeight(t, 500), 0.f);
  EXPECT_EQ(trapezoidWeight(t, 500.1f), 0.f);
  // Smoothstep is 1/2 at the ramp middle and g(1/4) = 5/32 on the way up, 1 - 5/32 on the way down.
  EXPECT_FLOAT_EQ(trapezoidWeight(t, 150), 0.5f);
  EXPECT_FLOAT_EQ(trapezoidWeight(t, 125), 5.f / 32.f);
  EXPECT_FLOAT_EQ(trapezoidWeight(t, 350), 1.f - 5.f / 32.f);
  Rgbaf c = evaluateTrapezoids(&t, 1, TfMode::Overlapping, 250);
  EXPECT_FLOAT_EQ(c.a, 0.5f);
  EXPECT_FLOAT_EQ(c.r, 0.2f);
  EXPECT_FLOAT_EQ(c.g, 0.4f);
  EXPECT_FLOAT_EQ(c.b, 0.6f);
  EXPECT_FLOAT_EQ(evaluateTrapezoids(&t, 1, TfMode::Overlapping, 150).a, 0.25f);
}

TEST(Trapezoid, SmoothstepIsTheRamp) {
  // The paper's printed g(t) = t^2 (3 - 3t) gives g(1) = 0; the ramp is t^2 (3 - 2t).
  EXPECT_EQ(smoothRamp(0.f), 0.f);
  EXPECT_EQ(smoothRamp(1.f), 1.f);
  EXPECT_FLOAT_EQ(smoothRamp(0.3f), 0.09f * (3.f - 0.6f));
  EXPECT_EQ(smoothRamp(-1.f), 0.f);
  EXPECT_EQ(smoothRamp(2.f), 1.f);
}

TEST(Trapezoid, ContinuousWithZeroSlopeAtRampEnds) {
  Trapezoid t = band(0, 100, 200, 400, 1, 1, 1, 1);
  const float h = 1e-2f;
  for (float corner : {0.f, 100.f, 200.f, 400.f}) {
    float lo = trapezoidWeight(t, corner - h), mid = trapezoidWeight(t, corner), hi = trapezoidWeight(t, corner + h);
    EXPECT_NEAR(lo, mid, 1e-4) << "continuity at " << corner;
    EXPECT_NEAR(hi, mid, 1e-4) << "continuity at " << corner;
    // One-sided slopes inside the ramps vanish like h (derivative of smoothstep is 6t(1-t)).
    EXPECT_LT(std::fabs(hi - mid) / h, 1e-3) << "slope right of " << corner;
    EXPECT_LT(std::fabs(mid - lo) / h, 1e-3) << "slope left of " << corner;
  }
  // The slope in the ramp middle is 1.5 / width (smoothstep's g'(1/2) = 3/2).
  float s = (trapezoidWeight(t, 50 + h) - trapezoidWeight(t, 50 - h)) / (2 * h);
  EXPECT_NEAR(s, 1.5f / 100.f, 1e-4);
}

TEST(Trapezoid, LinearRampFlag) {
  Trapezoid t = band(0, 100, 200, 400, 1, 1, 1, 1);
  t.ramp = RampShape::Linear;
  EXPECT_FLOAT_EQ(trapezoidWeight(t, 25), 0.25f);
  EXPECT_FLOAT_EQ(trapezoidWeight(t, 300), 0.5f);
  EXPECT_FLOAT_EQ(trapezoidWeight(t, 350), 0.25f);
  EXPECT_EQ(trapezoidWeight(t, 150), 1.f);
  // The default stays smoothstep.
  EXPECT_EQ(Trapezoid{}.ramp, RampShape::Smooth);
}

TEST(Trapezoid, ZeroWidthRampIsAStep) {
  Trapezoid t = band(10, 10, 20, 20, 1, 1, 1, 0.7f);
  EXPECT_EQ(trapezoidWeight(t, 9.999f), 0.f);
  EXPECT_EQ(trapezoidWeight(t, 10), 1.f);
  EXPECT_EQ(trapezoidWeight(t, 20), 1.f);
  EXPECT_EQ(trapezoidWeight(t, 20.001f), 0.f);
}

TEST(Trapezoid, OverlapAddsOpacityAndMixesColourByOpacity) {
  Trapezoid two[2] = {band(0, 10, 20, 40, 1, 0, 0, 0.3f), band(20, 40, 60, 70, 0, 0, 1, 0.5f)};
  // At 30 both ramps are half way: w = 0.5 each -> a = 0.15 + 0.25.
  Rgbaf c = evaluateTrapezoids(two, 2, TfMode::Overlapping, 30);
  EXPECT_FLOAT_EQ(c.a, 0.4f);
  EXPECT_FLOAT_EQ(c.r, 0.15f / 0.4f);
  EXPECT_FLOAT_EQ(c.b, 0.25f / 0.4f);
  EXPECT_FLOAT_EQ(c.g, 0.f);
  // Off the overlap only one band counts.
  c = evaluateTrapezoids(two, 2, TfMode::Overlapping, 15);
  EXPECT_FLOAT_EQ(c.a, 0.3f);
  EXPECT_FLOAT_EQ(c.r, 1.f);
}

TEST(Trapezoid, OverlapClampsToOne) {
  Trapezoid two[2] = {band(0, 0, 100, 100, 1, 1, 0, 0.8f), band(50, 50, 150, 150, 0, 1, 1, 0.7f)};
  Rgbaf c = evaluateTrapezoids(two, 2, TfMode::Overlapping, 75);
  EXPECT_EQ(c.a, 1.f);
  EXPECT_FLOAT_EQ(c.r, 0.8f / 1.5f);
  EXPECT_FLOAT_EQ(c.g, 1.f);
  EXPECT_FLOAT_EQ(c.b, 0.7f / 1.5f);
  // Max mode (VTK harness "combine max") takes the larger one.
  EXPECT_FLOAT_EQ(evaluateTrapezoids(two, 2, TfMode::Max, 75).a, 0.8f);
}

TEST(Trapezoid, BandScaleHidesBands) {
  Trapezoid two[2] = {band(0, 0, 100, 100, 1, 0, 0, 0.4f), band(50, 50, 150, 150, 0, 0, 1, 0.6f)};
  const float keepSecond[2] = {0.f, 1.f};
  Rgbaf c = evaluateTrapezoids(two, 2, TfMode::Overlapping, 75, keepSecond);
  EXPECT_FLOAT_EQ(c.a, 0.6f);
  EXPECT_FLOAT_EQ(c.b, 1.f);
  EXPECT_FLOAT_EQ(c.r, 0.f);
}

TEST(Trapezoid, TransparentValuesTakeTheNearestBandColour) {
  Trapezoid two[2] = {band(0, 10, 20, 30, 1, 0, 0, 0.5f), band(100, 110, 120, 130, 0, 0, 1, 0.5f)};
  Rgbaf c = evaluateTrapezoids(two, 2, TfMode::Overlapping, 40);
  EXPECT_EQ(c.a, 0.f);
  EXPECT_EQ(c.r, 1.f);
  c = evaluateTrapezoids(two, 2, TfMode::Overlapping, 90);
  EXPECT_EQ(c.a, 0.f);
  EXPECT_EQ(c.b, 1.f);
}

TEST(Trapezoid, DisjointModeNeverMixesTwoBands) {
  TransferFunction tf = loadTransferFunction("mri-layers");
  ASSERT_EQ(tf.mode, TfMode::Disjoint);
  ASSERT_EQ(tf.bands.size(), 3u);
  std::vector<Trapezoid> s = tf.shapes();
  int nonZeroSeen[3] = {0, 0, 0};
  for (int i = 0; i <= 4 * 4096; ++i) {
    float v = float(i) * 0.25f;
    int active = 0, which = -1;
    for (int j = 0; j < 3; ++j)
      if (trapezoidWeight(s[std::size_t(j)], v) > 0.f) ++active, which = j;
    ASSERT_LE(active, 1) << "two bands at " << v;
    Rgbaf c = evaluateTrapezoids(s.data(), 3, TfMode::Disjoint, v);
    if (which >= 0) {
      ++nonZeroSeen[which];
      const Trapezoid& t = s[std::size_t(which)];
      EXPECT_EQ(c.r, t.r);  // the band's own colour, never a blend
      EXPECT_EQ(c.g, t.g);
      EXPECT_EQ(c.b, t.b);
      EXPECT_FLOAT_EQ(c.a, trapezoidWeight(t, v) * t.opacity);
    } else {
      EXPECT_EQ(c.a, 0.f);
    }
  }
  for (int j = 0; j < 3; ++j) EXPECT_GT(nonZeroSeen[j], 1000);
  // The gaps of DESIGN.md stay empty; the paper's band edges are in.
  EXPECT_EQ(tf.evaluate(0).a, 0.f);
  EXPECT_EQ(tf.evaluate(1896).a, 0.f);
  EXPECT_EQ(tf.evaluate(3016).a, 0.f);
  EXPECT_GT(tf.evaluate(1000).a, 0.f);
  EXPECT_GT(tf.evaluate(2500).a, 0.f);
  EXPECT_GT(tf.evaluate(3500).a, 0.f);
}

TEST(Trapezoid, BandsOverlapRule) {
  EXPECT_TRUE(bandsOverlap(band(0, 1, 2, 10, 1, 1, 1, 1), band(5, 6, 7, 8, 1, 1, 1, 1)));
  EXPECT_FALSE(bandsOverlap(band(0, 1, 2, 10, 1, 1, 1, 1), band(11, 12, 13, 14, 1, 1, 1, 1)));
  // Touching where a ramp ends is fine (the ramp is 0 there); two steps touching are not.
  EXPECT_FALSE(bandsOverlap(band(0, 1, 2, 10, 1, 1, 1, 1), band(10, 12, 13, 14, 1, 1, 1, 1)));
  EXPECT_TRUE(bandsOverlap(band(0, 1, 10, 10, 1, 1, 1, 1), band(10, 10, 13, 14, 1, 1, 1, 1)));
  // A band with opacity 0 is never non-zero.
  EXPECT_FALSE(bandsOverlap(band(0, 1, 2, 10, 1, 1, 1, 0), band(5, 6, 7, 8, 1, 1, 1, 1)));
}

}  // namespace
}  // namespace ll
