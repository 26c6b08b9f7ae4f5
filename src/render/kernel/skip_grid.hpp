#pragma once
// Min-max brick grid for empty-space skipping (plain view; the backend owns the memory).
//
// Brick (bx, by, bz) covers the voxel-space cell region [b*B, (b+1)*B) per axis. Its value
// range is taken over voxels [b*B - 1, (b+1)*B + 1] (clamped): trilinear interpolation anywhere
// in the region reads voxels up to (b+1)*B, and the extra voxel on each side keeps a sample that
// a rounding error puts just across a brick face covered. So a brick whose range the TF maps to
// zero opacity contains no sample with non-zero opacity, and skipping never changes the image.
#include <cstdint>

#include "core/hd.hpp"
#include "core/math.hpp"
#include "render/kernel/kmath.hpp"

namespace ll::render {

// Fine flags' label bit, and the same bit in the lens tables' fine words (LensTables::fineWords,
// whose low bits are three per table).
constexpr std::uint8_t kFineOneLabel = 8;
constexpr std::uint32_t kWordOneLabel = 1u << 31;
// Fine flags' bits 5-7 (render/common/skip_flags.hpp, markEmptyRadii): for an empty block (bit 0
// clear), the radius r of the largest cube of (2r + 1)^3 fine blocks around it whose blocks in
// the grid are all empty, so a ray in the block jumps to where it leaves the cube. r >= 1 says
// that the block and its 26 neighbours are empty: blocks that touch share voxels, so their
// ranges overlap and the 27 make one interval of zero opacity, the test pre-integrated frames
// need (every segment into, inside and out of the block is transparent). In the lens tables'
// fine words, table t's radius sits at bit kWordRadiusShift + 3t.
constexpr int kFineRadiusShift = 5;
constexpr int kFineRadiusMax = 7;
constexpr int kWordRadiusShift = 16;

struct BrickRange {
  float lo, hi;  // real values (rescaled), over the brick and its border voxels
  // Left uninitialised by default, so that a std::vector of a 640^3 volume's fine blocks
  // (33 M, 266 MB) is not zeroed on one thread before the parallel build writes every entry.
  LL_HD_INLINE BrickRange() {}
  LL_HD_INLINE constexpr BrickRange(float l, float h) : lo(l), hi(h) {}
};

struct SkipGridView {
  const BrickRange* ranges = nullptr;  // bx fastest
  const std::uint8_t* visible = nullptr;  // per brick: 1 if the context TF can be non-zero there
  int bx = 0, by = 0, bz = 0;
  int brickSize = 8;
  float invBrickSize = 0.125f;
  // A coarser level, the upper nodes of the octree (the CPU backend sets it; null elsewhere):
  // blocks of coarseBricks^3 bricks with one byte each, bit 0 = some brick of the block is
  // visible (else the march jumps over the whole block), bit 1 = all are (the march takes the
  // block as one segment). Made from `visible`, so only classifiers whose visibility is those
  // brick flags use it (PerRay::kBrickFlags, march.hpp).
  const std::uint8_t* coarseFlags = nullptr;
  int cbx = 0, cby = 0, cbz = 0;
  int coarseSize = 32;  // voxels (brickSize * coarseBricks)
  float invCoarseSize = 1.f / 32.f;
  // A finer level, for the CPU's ray packets (render/cpu/packet_march.hpp; null elsewhere):
  // blocks of fineSize voxels (a power of two that divides brickSize, itself a power of two),
  // x fastest, one byte each: bit 0 = the block is visible (its range, over exactly the voxels
  // its points interpolate from, can be non-zero under the context TF), bit 1 = its brick's
  // `visible`, bit 2 = its coarse block's "some brick visible"; on a label-aware frame bit 3
  // (kFineOneLabel) = every value of its range has the same label (skip_flags.hpp, oneLabelOver);
  // bit 4 unused; bits 5-7 the block's empty cube (kFineRadiusShift).
  // 3 bytes of padding follow the last (32-bit gathers).
  const std::uint8_t* fineFlags = nullptr;
  int fbx = 0, fby = 0, fbz = 0;
  int fineSize = 2;
  float invFineSize = 0.5f;

  LL_HD_INLINE bool valid() const { return ranges != nullptr && bx > 0; }
  LL_HD_INLINE int brickOf(Vec3f p, int& ix, int& iy, int& iz) const {
    ix = kclampi(int(p.x * invBrickSize), 0, bx - 1);
    iy = kclampi(int(p.y * invBrickSize), 0, by - 1);
    iz = kclampi(int(p.z * invBrickSize), 0, bz - 1);
    return (iz * by + iy) * bx + ix;
  }
  LL_HD_INLINE int coarseOf(Vec3f p, int& ix, int& iy, int& iz) const {
    ix = kclampi(int(p.x * invCoarseSize), 0, cbx - 1);
    iy = kclampi(int(p.y * invCoarseSize), 0, cby - 1);
    iz = kclampi(int(p.z * invCoarseSize), 0, cbz - 1);
    return (iz * cby + iy) * cbx + ix;
  }
};

}  // namespace ll::render
