// Baked tables: 1-D table vs direct evaluation, per-band tables, and the pre-integrated table
// (Engel, Kraus, Ertl 2001) against brute-force numeric integration along a ray segment.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "transfer/baked_tf.hpp"
#include "transfer/tf_io.hpp"

namespace ll {
namespace {

// Reference: integrate a segment of `units` opacity units whose value runs linearly from sf to
// sb with n tiny steps of direct evaluation, front to back; returns colour NOT premultiplied.
Rgbaf bruteForceSegment(const TransferFunction& tf, double sf, double sb, double units, int n = 20000) {
  double C[3] = {0, 0, 0}, A = 0;
  const std::vector<Trapezoid> s = tf.shapes();
  for (int k = 0; k < n; ++k) {
    double v = sf + (sb - sf) * (k + 0.5) / n;
    Rgbaf e = evaluateTrapezoids(s.data(), int(s.size()), tf.mode, float(v));
    double a = 1.0 - std::pow(1.0 - std::min(double(e.a), 1.0 - 1e-6), units / n);
    double w = (1 - A) * a;
    C[0] += w * e.r, C[1] += w * e.g, C[2] += w * e.b;
    A += w;
  }
  if (A <= 0) return {};
  return Rgbaf{float(C[0] / A), float(C[1] / A), float(C[2] / A), float(A)};
}

TEST(BakedTf, SizeChosenFromTheRange) {
  TransferFunction tf = loadTransferFunction("ct-head");
  EXPECT_EQ(BakedTf(tf, 0, 4095).size(), 4096);    // 12-bit data: one entry per value
  EXPECT_EQ(BakedTf(tf, 0, 255).size(), 256);      // uint8: one entry per value
  EXPECT_EQ(BakedTf(tf, 0, 10).size(), 256);       // at least 256
  EXPECT_EQ(BakedTf(tf, -1024, 3071).size(), 4096);
  EXPECT_EQ(BakedTf::autoSize(-32768, 32767), 4096);  // at most 4096 from the range alone
  // ... but grown for the 40 HU muscle ramp: 1e-3 accuracy needs about 2.7 HU spacing.
  EXPECT_EQ(BakedTf(tf, -32768, 32767).size(), 16384);
  BakeOptions o;
  o.size = 1000;
  EXPECT_EQ(BakedTf(tf, 0, 1, o).size(), 1000);
}

TEST(BakedTf, TableMatchesDirectEvaluationWithin1e3) {
  for (const char* name : {"ct-head", "mri-layers"}) {
    TransferFunction tf = loadTransferFunction(name);
    const float lo = name[0] == 'c' ? -1024.f : 0.f, hi = name[0] == 'c' ? 3071.f : 4095.f;
    BakedTf baked(tf, lo, hi);
    TfTableView t = baked.view();
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(lo, hi);
    double worstA = 0, worstC = 0;
    for (int i = 0; i < 20000; ++i) {
      float v = u(rng);
      Rgbaf d = tf.evaluate(v), l = t.lookup(v);
      // Steps (disjoint band edges) cannot be met by interpolation within one entry; skip the
      // one entry around each edge.
      bool nearStep = false;
      for (const auto& b : tf.bands)
        for (float e : {b.shape.b0, b.shape.b3}) nearStep |= std::fabs(v - e) < 1.01f * (hi - lo) / (t.size - 1);
      if (nearStep) continue;
      worstA = std::max(worstA, double(std::fabs(d.a - l.a)));
      // Premultiplied colour is what the compositing sees.
      worstC = std::max({worstC, double(std::fabs(d.a * d.r - l.a * l.r)), double(std::fabs(d.a * d.g - l.a * l.g)),
                         double(std::fabs(d.a * d.b - l.a * l.b))});
    }
    EXPECT_LT(worstA, 1e-3) << name;
    EXPECT_LT(worstC, 1e-3) << name;
  }
}

TEST(BakedTf, PerBandTablesHoldOneBandEach) {
  TransferFunction tf = loadTransferFunction("ct-head");
  BakedTf baked(tf, -1024, 3071);
  TfTableView t = baked.view();
  ASSERT_EQ(t.bandCount, 3);
  for (float v : {-100.f, 20.f, 60.f, 120.f, 400.f, 1500.f})
    for (int j = 0; j < 3; ++j) {
      const Trapezoid& s = tf.bands[std::size_t(j)].shape;
      Rgbaf e = t.lookupBand(j, v);
      EXPECT_NEAR(e.a, trapezoidWeight(s, v) * s.opacity, 1e-3) << j << " at " << v;
      EXPECT_FLOAT_EQ(e.r, s.r);
    }
}

TEST(BakedTf, PreintegratedMatchesNumericIntegration) {
  TransferFunction tf = loadTransferFunction("ct-head");
  BakeOptions o;
  o.preintegrated = true;
  o.preintSize = 128;
  const float lo = -1024, hi = 3071;
  BakedTf baked(tf, lo, hi, o);
  TfTableView t = baked.view();
  ASSERT_TRUE(t.hasPreintegrated());
  ASSERT_EQ(t.preintSize, 128);
  auto node = [&](int i) { return lo + (hi - lo) * float(i) / 127.f; };
  double worstA = 0, worstC = 0;
  for (int i = 0; i < 128; i += 3)
    for (int j = 0; j < 128; j += 5) {
      Rgbaf ref = bruteForceSegment(tf, node(i), node(j), 1.0, 4000);
      Rgbaf e = t.lookupPreint(node(i), node(j));
      worstA = std::max(worstA, double(std::fabs(e.a - ref.a)));
      worstC = std::max({worstC, double(std::fabs(e.a * e.r - ref.a * ref.r)), double(std::fabs(e.a * e.g - ref.a * ref.g)),
                         double(std::fabs(e.a * e.b - ref.a * ref.b))});
    }
  EXPECT_LT(worstA, 2e-3);
  EXPECT_LT(worstC, 2e-3);
  // A constant segment is the 1-D table's opacity.
  for (int i = 0; i < 128; i += 7) EXPECT_NEAR(t.lookupPreint(node(i), node(i)).a, tf.evaluate(node(i)).a, 1e-3);
}

TEST(BakedTf, PreintegratedOpacityCorrectsExactlyForOtherSteps) {
  TransferFunction tf = loadTransferFunction("ct-head");
  BakeOptions o;
  o.preintegrated = true;
  o.preintSize = 64;
  const float lo = -1024, hi = 3071;
  BakedTf baked(tf, lo, hi, o);
  TfTableView t = baked.view();
  auto node = [&](int i) { return lo + (hi - lo) * float(i) / 63.f; };
  // The same value change over 0.5 and 2.5 opacity units: 1 - (1 - a)^(step/unit).
  for (auto [i, j] : {std::pair{10, 20}, {17, 19}, {20, 40}, {30, 16}})
    for (double units : {0.5, 2.5}) {
      Rgbaf ref = bruteForceSegment(tf, node(i), node(j), units, 4000);
      float a = stepOpacity(t.lookupPreint(node(i), node(j)).a, float(units));
      EXPECT_NEAR(a, ref.a, 2e-3) << i << "->" << j << " over " << units;
    }
}

TEST(BakedTf, ThinLayerIsKeptByPreintegrationAndMissedByPointSampling) {
  // A layer 4 units wide; one step of the ray changes the value by 200 units, from 900 to 1100.
  TransferFunction tf;
  tf.name = "thin";
  tf.bands.push_back({"layer", Trapezoid{1000, 1001, 1003, 1004, 1, 0.5f, 0.2f, 1.f}});
  BakeOptions o;
  o.preintegrated = true;
  BakedTf baked(tf, 0, 4095, o);
  TfTableView t = baked.view();
  // Point sampling sees the two ends of the step only: nothing.
  EXPECT_EQ(t.lookup(900).a, 0.f);
  EXPECT_EQ(t.lookup(1100).a, 0.f);
  // Pre-integration sees the layer the segment passes through, front to back and back to front.
  Rgbaf ref = bruteForceSegment(tf, 900, 1100, 1.0, 200000);
  Rgbaf e = t.lookupPreint(900, 1100);
  EXPECT_GT(ref.a, 0.05f);
  EXPECT_NEAR(e.a, ref.a, 0.1 * ref.a);
  EXPECT_NEAR(t.lookupPreint(1100, 900).a, ref.a, 0.1 * ref.a);
  EXPECT_NEAR(e.r, 1.f, 1e-3);
  EXPECT_NEAR(e.g, 0.5f, 1e-3);
  // Per-band pre-integrated tables for the lens.
  ASSERT_NE(t.bandPreint, nullptr);
  EXPECT_NEAR(t.lookupPreintBand(0, 900, 1100).a, e.a, 1e-4);
}

TEST(BakedTf, StepOpacity) {
  EXPECT_FLOAT_EQ(stepOpacity(0.6f, 0.5f), 1.f - std::sqrt(0.4f));  // VTK README: A = 0.6 -> 0.368 per half voxel
  EXPECT_NEAR(stepOpacity(0.6f, 0.5f), 0.368f, 1e-3);
  EXPECT_EQ(stepOpacity(1.f, 0.1f), 1.f);
  EXPECT_EQ(stepOpacity(0.f, 3.f), 0.f);
  EXPECT_FLOAT_EQ(stepOpacity(0.3f, 1.f), 0.3f);
}

}  // namespace
}  // namespace ll
