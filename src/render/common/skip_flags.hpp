#pragma once
// The flags of the skipping levels (render/kernel/skip_grid.hpp) for one step-corrected table:
// the coarse blocks' "some / all bricks visible" from the brick flags, and the fine blocks'
// three bits (own range visible, brick visible, coarse block has a visible brick). The renderer
// builds them for the context table; LensTables for each lens table, so a lens ray in the ray
// packets skips by the union of the tables it uses.
#include <cstdint>
#include <vector>

#include "render/kernel/classifier.hpp"
#include "render/kernel/lanes.hpp"
#include "render/kernel/skip_grid.hpp"

namespace ll::render {

// Brick and block counts of a renderer's skipping levels.
struct SkipLevels {
  int bx = 0, by = 0, bz = 0;     // bricks
  int coarseBricks = 0;           // bricks per coarse block edge (<= 1: no coarse level)
  int cbx = 0, cby = 0, cbz = 0;  // coarse blocks
  int fbx = 0, fby = 0, fbz = 0;  // fine blocks (0: no fine level)
  int finePerBrick = 1;           // fine blocks per brick edge
};

// Coarse flags (bit 0: some brick of the block visible, bit 1: all are) from per-brick flags.
std::vector<std::uint8_t> coarseSkipFlags(const std::vector<std::uint8_t>& bricks, const SkipLevels& s);

// Fine flags: bit 0 = `range` is non-zero over the block's range, bit 1 = its brick's flag, bit 2
// = its coarse block's bit 0 (set when there is no coarse level); then `padding` zero bytes (the
// packets' 32-bit gathers of the last block). Parallel over z (call it inside the backend's arena).
std::vector<std::uint8_t> fineSkipFlags(const std::vector<BrickRange>& fineRanges, const OpacityRangeView& range,
                                        const std::vector<std::uint8_t>& bricks,
                                        const std::vector<std::uint8_t>& coarse, const SkipLevels& s,
                                        std::size_t padding = 0);

// True when every value in [lo, hi] has the same label under `bands` (LabelBandsView::labelOf:
// the first band that holds it, 0 for none): a fine block with such a range has one label at
// all 8 corners of every cell its samples read, so the label-aware value is the plain trilinear
// one there (the ray packets' kFineOneLabel bit). exact: the volume's values are used as
// stored (slope 1, intercept 0), so the range's ends are the very values the packets compare;
// otherwise the test keeps a few float ulps from the band ends (the packets rescale in float,
// the ranges come from doubles).
bool oneLabelOver(const LabelBandsView& bands, float lo, float hi, bool exact);

// Writes bits 5-7 of the fbx * fby * fbz fine flags (kFineRadiusShift): for a block that is
// empty (bit 0 clear) the radius r <= kFineRadiusMax of the largest cube of (2r + 1)^3 blocks
// around it whose blocks inside the grid are all empty; 0 for the other blocks. (A cube may
// reach past the grid's faces: a ray's span ends on the voxel box, whose face points read only
// the edge voxels, of edge blocks that such a cube holds.) The Chebyshev distance to the
// nearest non-empty block, capped at kFineRadiusMax + 1 and separable: capped min-max windows
// along x, y and z over whole rows (vectorised). Parallel over z, as fineSkipFlags.
void markEmptyRadii(std::uint8_t* flags, int fbx, int fby, int fbz);

}  // namespace ll::render
