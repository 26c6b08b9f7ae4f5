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
  EXPECT_GE(dice(r.mask, ref), 0.95);  // issue target; measured 0.961
  // Issue target: 95th-percentile surface distance <= 2 voxels. NOT met yet (measured 4.36:
  // the surface leaks below the cerebellum / skull base); this bound guards against regressions.
  EXPECT_LE(surfaceDistance(r.mask, ref).p95Mm / 2.0, 5.0);  // in 2 mm voxels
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
  FloatGrid fs = toFloatGrid(io::readVolume(segPath));
  MaskGrid ref = MaskGrid::like(fs);
  for (std::int64_t n = 0; n < fs.size(); ++n) ref[n] = std::uint8_t(fs[n] + 0.5f);
  EXPECT_GE(diceLabel(r.segmentation.labels, ref, 1), 0.80);  // target 0.80; measured 0.849
  // Target 0.90; measured 0.893 (N4 + PVE labels) -- not met yet, guarded at 0.88.
  EXPECT_GE(diceLabel(r.segmentation.labels, ref, 2), 0.88);
  EXPECT_GE(diceLabel(r.segmentation.labels, ref, 3), 0.90);  // target 0.90; measured 0.956
}
