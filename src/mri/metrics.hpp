#pragma once
// Overlap and surface-distance scores for masks and label maps.
#include <cstdint>

#include "mri/grid.hpp"

namespace ll::mri {

// 2|A∩B| / (|A|+|B|) of the voxels where a != 0 and b != 0. Both empty: 1.
double dice(const MaskGrid& a, const MaskGrid& b);
// Dice of label `label` in two label maps.
double diceLabel(const MaskGrid& a, const MaskGrid& b, std::uint8_t label);

struct SurfaceDistance {
  double meanMm = 0, p95Mm = 0, maxMm = 0;  // symmetric: over both surfaces' voxels
};
// Distances between the boundary voxels of a and b (see morphology.hpp boundary()).
SurfaceDistance surfaceDistance(const MaskGrid& a, const MaskGrid& b);

}  // namespace ll::mri
