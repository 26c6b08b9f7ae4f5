#pragma once
// Binary morphology on masks (value != 0 is "in"): hole filling, connected components and an
// exact Euclidean distance transform in mm (anisotropic spacing respected).
#include "mri/grid.hpp"

namespace ll::mri {

// Sets every voxel not 6-connected to the grid border through background to 1 ("3-D fill holes").
MaskGrid fillHoles(const MaskGrid& m);
// Keeps the largest 6-connected foreground component.
MaskGrid largestComponent(const MaskGrid& m);
// Squared distance (mm^2) from each voxel to the nearest voxel with feature != 0
// (Felzenszwalb & Huttenlocher 2012, separable, exact). No feature at all: +inf everywhere.
FloatGrid distanceSquaredMm(const MaskGrid& feature);
// Voxels of m with at least one 6-neighbour outside m (or on the grid border).
MaskGrid boundary(const MaskGrid& m);
// Dilation / erosion by a ball of radius r mm (through the distance transform).
MaskGrid dilateMm(const MaskGrid& m, double radiusMm);
MaskGrid erodeMm(const MaskGrid& m, double radiusMm);

}  // namespace ll::mri
