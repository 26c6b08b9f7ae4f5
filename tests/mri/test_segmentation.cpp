#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "mri/bands.hpp"
#include "mri/metrics.hpp"
#include "mri/pipeline.hpp"
#include "mri/tissue_segmentation.hpp"
#include "phantom.hpp"

using namespace ll;
using namespace ll::mri;

namespace {
// The phantom's brain (r < rGm) with its labels restricted to the brain.
MaskGrid brainLabels(const test::Phantom& p) {
  MaskGrid l = p.labels;
  for (std::int64_t n = 0; n < l.size(); ++n)
    if (!p.brain[n]) l[n] = 0;
  return l;
}
}  // namespace

TEST(Segmentation, PhantomRecoversLabelsAndMeans) {
  test::PhantomSpec s;
  s.noise = 8.0;  // SNR ~ 5 between GM and WM
  test::Phantom ph = test::makePhantom(s);
  const MaskGrid truth = brainLabels(ph);
  // Default (FAST's log-domain classes, 1/mm weights) and the linear-intensity variant.
  for (bool fastChoices : {true, false}) {
    SCOPED_TRACE(fastChoices ? "log-domain classes" : "linear classes");
    SegmentationOptions o;
    o.biasCorrection = false;
    o.logIntensities = o.weightsPerMm = fastChoices;
    SegmentationResult r = segmentTissues(ph.image, ph.brain, o);
    EXPECT_GT(diceLabel(r.labels, truth, 1), 0.90);
    EXPECT_GT(diceLabel(r.labels, truth, 2), 0.95);
    EXPECT_GT(diceLabel(r.labels, truth, 3), 0.97);
    // Means are reported on the intensities themselves either way.
    ASSERT_EQ(r.mean.size(), 3u);
    EXPECT_NEAR(r.mean[0], s.csf, 4.0);
    EXPECT_NEAR(r.mean[1], s.gm, 3.0);
    EXPECT_NEAR(r.mean[2], s.wm, 3.0);
    // Partial-volume fractions sum to 1 in the mask and are 0 outside.
    for (std::int64_t n = 0; n < ph.brain.size(); n += 97) {
      double sum = r.pve[0][n] + r.pve[1][n] + r.pve[2][n];
      EXPECT_NEAR(sum, ph.brain[n] ? 1.0 : 0.0, 1e-4);
    }
  }
}

TEST(Bands, RemapIsExactOnKnownValues) {
  // Tissue values 0..199 per label: percentiles 0.5 / 99.5 are 0.995 and 198.005.
  FloatGrid img(Dims{200, 3, 1}, Vec3{1, 1, 1});
  MaskGrid lab = MaskGrid::like(img);
  for (int l = 0; l < 3; ++l)
    for (int i = 0; i < 200; ++i) {
      img(i, l, 0) = float(i);
      lab(i, l, 0) = std::uint8_t(l + 1);
    }
  BandSet bands;
  bands.lowPercentile = 0.0;
  bands.highPercentile = 100.0;
  LayeredVolume lv = remapBands(img, lab, bands);
  EXPECT_EQ(lv.layers(0, 0, 0), 1);
  EXPECT_EQ(lv.layers(199, 0, 0), 1892);
  EXPECT_EQ(lv.layers(0, 1, 0), 1900);
  EXPECT_EQ(lv.layers(199, 1, 0), 3013);
  EXPECT_EQ(lv.layers(0, 2, 0), 3020);
  EXPECT_EQ(lv.layers(199, 2, 0), 4095);
  // Linear in between: value 100 of 199 in the GM band.
  EXPECT_EQ(lv.layers(100, 1, 0), std::uint16_t(std::lround(1900 + 100.0 / 199.0 * 1113.0)));
  // Default robust range clamps the extremes; every value stays inside its band (gaps empty).
  LayeredVolume rb = remapBands(img, lab, BandSet{});
  EXPECT_NEAR(rb.mapping[0].srcLo, 0.995, 1e-6);
  EXPECT_NEAR(rb.mapping[0].srcHi, 198.005, 1e-6);
  for (int l = 0; l < 3; ++l)
    for (int i = 0; i < 200; ++i) {
      const auto v = rb.layers(i, l, 0);
      EXPECT_GE(v, bands.bands[std::size_t(l)].lo);
      EXPECT_LE(v, bands.bands[std::size_t(l)].hi);
    }
  EXPECT_EQ(rb.layers(0, 0, 0), 1);
  EXPECT_EQ(rb.layers(199, 2, 0), 4095);
}

TEST(Bands, BackgroundZeroAndValidation) {
  FloatGrid img(Dims{4, 1, 1}, Vec3{1, 1, 1}, 50.f);
  MaskGrid lab = MaskGrid::like(img);
  lab(1, 0, 0) = 2;
  LayeredVolume lv = remapBands(img, lab, BandSet{});
  EXPECT_EQ(lv.layers(0, 0, 0), 0);
  EXPECT_EQ(lv.layers(1, 0, 0), (1900 + 3013 + 1) / 2);  // a constant tissue maps to its band's middle
  BandSet bad;
  bad.bands[1].lo = 1800;  // overlaps CSF
  EXPECT_THROW(bad.validate(), InputError);
  EXPECT_THROW(parseBandLimits("5", "--csf"), InputError);
  EXPECT_THROW(parseBandLimits("10,5000", "--csf"), InputError);
  EXPECT_EQ(parseBandLimits("10,20", "--csf").second, 20);
}

TEST(Pipeline, PhantomEndToEnd) {
  test::PhantomSpec s;
  s.bias = 0.2;
  test::Phantom ph = test::makePhantom(s);
  PipelineOptions o;
  PipelineResult r = runPipeline(ph.image, Mat4::scale(s.spacing), o);
  EXPECT_GT(dice(r.mask, ph.brain), 0.95);
  EXPECT_GT(diceLabel(r.segmentation.labels, brainLabels(ph), 3), 0.95);
  EXPECT_EQ(r.times.size(), 4u);  // extraction, N4 (the default), segmentation, band remap
  for (std::int64_t n = 0; n < r.mask.size(); ++n) {
    const auto v = r.layered.layers[n];
    if (!r.mask[n]) ASSERT_EQ(v, 0);
    else ASSERT_TRUE((v >= 1 && v <= 1892) || (v >= 1900 && v <= 3013) || (v >= 3020 && v <= 4095)) << v;
  }
}
