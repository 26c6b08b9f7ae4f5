// Real-data checks on the 2 mm MNI152 files (small and fast; the 1 mm scans are scored by
// `layerlens eval`, not here). Names start with "Real2mm" so CI can select or skip them.
#include <gtest/gtest.h>

#include "io/volume_io.hpp"
#include "mri/brain_extraction.hpp"
#include "mri/metrics.hpp"
#include "mri/morphology.hpp"
#include "mri/pipeline.hpp"
#include "support/test_data.hpp"

using namespace ll;
using namespace ll::mri;

namespace {
MaskGrid toMask(const Volume& v, double threshold) {
  FloatGrid g = toFloatGrid(v);
  MaskGrid m = MaskGrid::like(g);
  for (std::int64_t n = 0; n < g.size(); ++n) m[n] = g[n] > threshold ? 1 : 0;
  return m;
}
MaskGrid labels(const Volume& v) {
  FloatGrid g = toFloatGrid(v);
  MaskGrid m = MaskGrid::like(g);
  for (std::int64_t n = 0; n < g.size(); ++n) m[n] = std::uint8_t(g[n] + 0.5f);
  return m;
}
}  // namespace

TEST(Real2mm, Mni152BrainExtractionMeetsTargets) {
  const auto headPath = test::dataPath("groundtruth/skullstrip/mni152_t1_2mm_head.nii.gz");
  const auto maskPath = test::dataPath("groundtruth/skullstrip/mni152_t1_2mm_brain_mask.nii.gz");
  LL_REQUIRE_DATA(headPath);
  LL_REQUIRE_DATA(maskPath);
  Volume head = io::readVolume(headPath);
  MaskGrid ref = fillHoles(toMask(io::readVolume(maskPath), 0.5));
  FloatGrid img = toFloatGrid(head);
  BrainExtractionResult r = extractBrain(img, superiorInGridMm(head.worldFromVoxel()), {});
  EXPECT_GE(dice(r.mask, ref), 0.95);  // issue target; measured 0.985
  // Issue target: 95th-percentile surface distance <= 2 voxels (2 mm voxels); measured 2.00,
  // exactly at the bound (the distances are quantised: the next value is sqrt(5) = 2.24).
  EXPECT_LE(surfaceDistance(r.mask, ref).p95Mm / 2.0, 2.0);
}

TEST(Real2mm, Mni152FastInputSegmentationMeetsTargets) {
  const std::string dir = "groundtruth/tissue/mni152_2mm_fast/";
  const auto brainPath = test::dataPath(dir + "MNI152_T1_2mm_Brain.nii.gz");
  const auto maskPath = test::dataPath(dir + "MNI152_T1_2mm_Brain_Mask.nii.gz");
  const auto segPath = test::dataPath(dir + "MNI152_T1_2mm_Brain_FAST_seg.nii.gz");
  LL_REQUIRE_DATA(brainPath);
  LL_REQUIRE_DATA(segPath);
  Volume brain = io::readVolume(brainPath);
  PipelineOptions o;
  o.mask = toMask(io::readVolume(maskPath), 0.5);
  PipelineResult r = runPipeline(toFloatGrid(brain), brain.worldFromVoxel(), o);
  const MaskGrid ref = labels(io::readVolume(segPath));
  // Targets against FAST's seg; measured with log-domain classes and 1/mm MRF weights (FAST's).
  EXPECT_GE(diceLabel(r.segmentation.labels, ref, 1), 0.80);  // target 0.80; measured 0.906
  EXPECT_GE(diceLabel(r.segmentation.labels, ref, 2), 0.90);  // target 0.90; measured 0.910
  EXPECT_GE(diceLabel(r.segmentation.labels, ref, 3), 0.90);  // target 0.90; measured 0.953
  // Like for like: our labels are a PVE argmax, as FAST's pveseg is (measured CSF 0.978,
  // GM 0.940, WM 0.948; FAST's own seg and pveseg agree only to GM 0.897).
  const auto pvesegPath = test::dataPath(dir + "MNI152_T1_2mm_Brain_FAST_pveseg.nii.gz");
  LL_REQUIRE_DATA(pvesegPath);
  const MaskGrid pref = labels(io::readVolume(pvesegPath));
  EXPECT_GE(diceLabel(r.segmentation.labels, pref, 1), 0.90);
  EXPECT_GE(diceLabel(r.segmentation.labels, pref, 2), 0.90);
  EXPECT_GE(diceLabel(r.segmentation.labels, pref, 3), 0.90);
}
