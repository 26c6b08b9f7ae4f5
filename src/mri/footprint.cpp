#include "mri/footprint.hpp"

#include <algorithm>

namespace ll::mri {

MemoryEstimate pipelineFootprint(Dims dims, const PipelineOptions& o) {
  const std::uint64_t n = std::uint64_t(std::max<std::int64_t>(dims.count(), 0));
  const std::uint64_t k = std::uint64_t(std::max(o.segmentation.classes, 1));
  const std::uint64_t f = sizeof(float);
  MemoryEstimate e;
  // The caller's volume (up to float32), its float grid and runPipeline's clamped copy.
  e.items.push_back({"input grids", n * 3 * f});
  // PipelineResult: mask, brain, bias-corrected; and the copy that is segmented.
  e.items.push_back({"mask and brain", n * (1 + 3 * f)});
  // N4 (n4_bias.cpp): its mask and positive copies, the ITK images of both, the field, the result.
  const bool n4 = o.bias == BiasMethod::N4 || o.bias == BiasMethod::Both;
  const std::uint64_t n4Bytes = n4 ? n * (2 * (1 + f) + 3 * f + 2 * f) : 0;
  // Segmentation (tissue_segmentation.cpp), the brain taken as the whole grid: the compact index,
  // the intensities (three copies), the posteriors (two sets of k) and the result's labels,
  // partial volumes, corrected image and bias field.
  const std::uint64_t segBytes = n * (4 + 4 * f + 2 * k * f + 1 + k * f + 2 * f);
  if (n4Bytes > segBytes) e.items.push_back({"bias field (N4)", n4Bytes});
  else e.items.push_back({"segmentation", segBytes});
  // The layered volume and its labels, and the output volumes made from the result.
  e.items.push_back({"outputs", n * (2 + 1 + 1 + 1 + k * f + 2 * f)});
  return e;
}

}  // namespace ll::mri
