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

struct BrickRange {
  float lo, hi;  // real values (rescaled), over the brick and its border voxels
};

struct SkipGridView {
  const BrickRange* ranges = nullptr;  // bx fastest
  const std::uint8_t* visible = nullptr;  // per brick: 1 if the context TF can be non-zero there
  int bx = 0, by = 0, bz = 0;
  int brickSize = 8;
  float invBrickSize = 0.125f;

  LL_HD_INLINE bool valid() const { return ranges != nullptr && bx > 0; }
  LL_HD_INLINE int brickOf(Vec3f p, int& ix, int& iy, int& iz) const {
    ix = kclampi(int(p.x * invBrickSize), 0, bx - 1);
    iy = kclampi(int(p.y * invBrickSize), 0, by - 1);
    iz = kclampi(int(p.z * invBrickSize), 0, bz - 1);
    return (iz * by + iy) * bx + ix;
  }
};

}  // namespace ll::render
