#pragma once
// The min-max ranges of the skipping grid (render/kernel/skip_grid.hpp), built on the host for
// any backend: the bricks (edge B, a 1-voxel border) and, optionally, the fine blocks (edge F, no
// border) in one pass over the volume. The CPU renderer keeps both; the CUDA backend uploads the
// bricks. Classifying them for a TF is brickFlags() below and skip_flags.hpp.
#include <cstdint>
#include <vector>

#include "core/volume.hpp"
#include "render/kernel/classifier.hpp"
#include "render/kernel/skip_grid.hpp"

namespace ll::render {

// Blocks of edge B along an axis of n voxels: the cells [0, n-1] split into ceil((n-1)/B) (at
// least 1, for a one-voxel axis).
inline int blockCount(int n, int B) { return ((n > 1 ? n - 1 : 1) + B - 1) / B; }

// One level of ranges: block (x, y, z) at ranges[(z * by + y) * bx + x].
struct RangeLevel {
  int size = 0;                 // voxels per block edge (0: the level is off)
  int border = 0;               // voxels more on each side the range covers
  int bx = 0, by = 0, bz = 0;   // block counts (blockCount)
  std::vector<BrickRange> ranges;
};

struct BrickGrid {
  RangeLevel bricks;  // border 1 (skip_grid.hpp says why)
  RangeLevel fine;    // border 0: exactly the voxels its points interpolate from (empty when off)
};

// The range of block (kx, ky, kz) of edge B is the min and max of voxels [k*B - border, (k+1)*B +
// border] per axis, clamped to the volume, rescaled (slope, intercept in double, rounded to
// float). NaN voxels (float32) are left out. fineSize 0 (or not a power of two dividing
// brickSize) builds the bricks only.
//
// Both levels come from one pass: per slab of bricks along z, the voxels are reduced along z
// (slice by slice, contiguous: vectorised), then y, then x; a brick's z reduction is its fine
// slabs' plus its border slices. Parallel over brick slabs with oneTBB: call it inside the
// backend's task_arena to bound the threads. A 640^3 int16 volume takes ~0.1 s on 2 threads.
BrickGrid buildBrickGrid(const Volume& volume, int brickSize, int fineSize);

// Per block: 1 when `range` has a non-zero opacity somewhere in its range (parallel, as above).
std::vector<std::uint8_t> brickFlags(const std::vector<BrickRange>& ranges, const OpacityRangeView& range);

}  // namespace ll::render
