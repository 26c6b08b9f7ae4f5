#pragma once
// The whole T1 -> layered brain chain as one call (what `layerlens mri` runs):
//   brain extraction -> bias field -> tissue segmentation -> band remap.
// Everything stays on the input's grid; the caller turns the grids back into Volumes with
// the input's geometry (mri/grid.hpp toVolume).
#include <optional>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "core/volume.hpp"
#include "mri/bands.hpp"
#include "mri/brain_extraction.hpp"
#include "mri/n4_bias.hpp"
#include "mri/tissue_segmentation.hpp"

namespace ll::mri {

enum class BiasMethod {
  None,    // segment the raw intensities
  N4,      // ITK N4 on the brain, then segmentation without in-loop correction
  InLoop,  // FAST-style field estimated inside the segmentation EM loop
  Both,    // N4 first, then the in-loop correction on top
};
const char* biasMethodName(BiasMethod m);
std::optional<BiasMethod> parseBiasMethod(const std::string& name);

struct PipelineOptions {
  BrainExtractionOptions extraction;
  bool skipExtraction = false;       // input is already a brain: mask = input > 0 (holes filled)
  std::optional<MaskGrid> mask;      // an explicit brain mask (implies skipping extraction)
  BiasMethod bias = BiasMethod::N4;  // chosen by measurement (`layerlens eval bias`, docs/mri.md)
  N4Options n4;
  SegmentationOptions segmentation;
  BandSet bands;
  int threads = 0;
  // runPipeline refuses a grid whose buffers (mri/footprint.hpp) would need more, before allocating.
  std::uint64_t memoryCap = kDefaultMemoryCap;
};

struct StageTime {
  std::string stage;
  double seconds = 0;
};

struct PipelineResult {
  MaskGrid mask;                 // brain mask
  FloatGrid brain;               // input * mask
  FloatGrid biasCorrected;       // input / bias field, whole grid
  SegmentationResult segmentation;
  LayeredVolume layered;
  std::optional<BrainExtractionResult> extraction;
  std::vector<StageTime> times;
};

// image: real intensities on the input grid; worldFromVoxel: the input's RAS+ geometry (used
// for "superior"). Negative intensities are treated as background.
PipelineResult runPipeline(const FloatGrid& image, const Mat4& worldFromVoxel, const PipelineOptions& options,
                           const Sinks& sinks = {});

// The whole pipeline on a T1 Volume, giving its layered volume (uint16, on the T1's grid and
// geometry): what a viewer needs when it is handed a T1 instead of a layered volume.
Volume layerT1(const Volume& t1, const PipelineOptions& options, const Sinks& sinks = {});

// The stages runPipeline reports, weighted by their share of the time on Colin27 1 mm
// (docs/mri.md: extraction 5.5 s, N4 11.7 s, segmentation 5.7 s, band remap 0.06 s), so a
// reporter gives one percent and one ETA for the whole run (ll::ProgressReporter::setPlan).
// withFiles: also `layerlens mri`'s "read" (0.5 s) and "write" (2 s: eight gzipped volumes).
std::vector<ProgressStage> pipelineStages(const PipelineOptions& options, bool withFiles = false);

// Maps an n-class label map onto the three T1 tissues for the band remap: class 1 -> CSF,
// class n -> WM, the classes in between -> GM. Identity for n = 3.
MaskGrid tissueLabels(const MaskGrid& labels, int classes);

}  // namespace ll::mri
