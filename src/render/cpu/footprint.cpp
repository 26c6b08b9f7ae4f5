#include "render/cpu/footprint.hpp"

#include <algorithm>

#include "render/kernel/skip_grid.hpp"

namespace ll::render {

namespace {
// Blocks of B voxels (with the one-voxel overlap of buildRanges) over a grid, as it counts them.
std::uint64_t blocks(const Dims& d, int B) {
  auto n = [B](std::int64_t v) { return std::uint64_t((std::max<std::int64_t>(v - 1, 1) + B - 1) / B); };
  return n(d.x) * n(d.y) * n(d.z);
}
bool pow2(int v) { return v > 0 && (v & (v - 1)) == 0; }
}  // namespace

MemoryEstimate cpuRendererFootprint(const Volume& v, const CpuRendererOptions& o) {
  MemoryEstimate e;
  e.items.push_back({"volume", v.byteSize()});
  // CpuRenderer::buildGradients: four int16 per voxel (gradient, and the value where exact).
  if (o.gradients == GradientMode::Precomputed)
    e.items.push_back({"gradients", std::uint64_t(v.voxelCount()) * 4 * sizeof(std::int16_t)});
  const int B = std::max(o.brickSize, 2);
  // Per brick: its min-max range and its visibility flag; the coarse level is smaller still.
  e.items.push_back({"bricks", blocks(v.dims(), B) * (sizeof(BrickRange) + 2)});
  const int F = o.fineBrickSize;
  if (F > 0 && F < B && pow2(F) && pow2(B) && (o.coarseBricks <= 1 || pow2(o.coarseBricks)))
    e.items.push_back({"fine blocks", blocks(v.dims(), F) * (sizeof(BrickRange) + 3) + 3});
  return e;
}

}  // namespace ll::render
