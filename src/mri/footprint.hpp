#pragma once
// What runPipeline allocates for a T1 on a grid of `dims`, estimated before it does (runPipeline
// refuses a grid whose estimate is over PipelineOptions::memoryCap with an InputError naming the
// figure). Per voxel, the buffers alive at the pipeline's peak: the float copies of the input,
// the mask and brain grids the result keeps, and the larger of the stages' working sets (N4's
// ITK images, the segmentation's posteriors and partial volumes), plus the output volumes
// `layerlens mri` makes from the result. Checked against `/usr/bin/time -v` on Colin27 1 mm
// (docs/mri.md): the estimate is above the measured peak.
#include "core/memory_budget.hpp"
#include "core/volume.hpp"
#include "mri/pipeline.hpp"

namespace ll::mri {

MemoryEstimate pipelineFootprint(Dims dims, const PipelineOptions& options);

}  // namespace ll::mri
