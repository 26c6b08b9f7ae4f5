#pragma once
// What a CpuRenderer allocates for a volume, estimated before it does (the CpuRenderer
// constructor refuses a volume whose estimate is over CpuRendererOptions::memoryCap):
// the volume itself, the precomputed gradient records (GradientMode::Precomputed, built on the
// first shaded frame) and the empty-space skipping grids (bricks, the coarse level, fine blocks).
#include "core/memory_budget.hpp"
#include "core/volume.hpp"
#include "render/cpu/cpu_renderer.hpp"

namespace ll::render {

MemoryEstimate cpuRendererFootprint(const Volume& volume, const CpuRendererOptions& options);

}  // namespace ll::render
