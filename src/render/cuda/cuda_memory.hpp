#pragma once
// The device memory a CudaRenderer allocates, computed on the host before it allocates, and the
// refusal when that is over the limit: min(CudaRendererOptions::memoryCap when set, the device's
// free memory from cudaMemGetInfo). Plain C++ (no CUDA types): compiled in every build, so tests
// check it without a GPU, and cuda_renderer.cu calls the same functions with the real figures.
#include <cstdint>
#include <string>

#include "core/memory_budget.hpp"
#include "core/volume.hpp"
#include "render/cuda/cuda_renderer.hpp"

namespace ll::render {

// The largest TF table the host bakes (BakedTf::autoSize: up to 16,384 entries): every device
// table is counted at that size, so a later TF with narrower ramps does not outgrow the plan.
inline constexpr int kCudaMaxTableEntries = 16384;

struct CudaMemoryPlan {
  // Device bytes by buffer: volume (as stored; int32 as float32), volume texture (the 3D array of
  // CudaVolumeStorage::Texture), gradients and their texture (GradientMode::Precomputed, built at
  // the first shaded frame), skipping bricks (ranges, TF and lens flags), tables (the cached
  // step-corrected tables, each lens's and the faded context's). Frame buffers are not in it:
  // their size is the camera's (cudaImageBytes, checked when a frame grows them).
  MemoryEstimate estimate;
  // options.gradients, or OnTheFly when the precomputed grid alone does not fit (the CPU's grid
  // steps down in the same way): shading stays, only slower.
  GradientMode gradients = GradientMode::OnTheFly;
};

// The buffers of a volume of `dims` x `type` under `options` (no check).
MemoryEstimate cudaMemoryEstimate(Dims dims, VoxelType type, const CudaRendererOptions& options);

// The plan for the renderer's constructor: cudaMemoryEstimate, checked against the limit. Throws
// InputError(context, "memory", "rendering on the GPU needs T (parts), over the memory cap ...")
// over options.memoryCap, or InputError(context, "device memory", "... over the F free on <device>")
// over deviceFreeBytes; the precomputed gradients are dropped first (CudaMemoryPlan::gradients).
CudaMemoryPlan planCudaMemory(Dims dims, VoxelType type, const CudaRendererOptions& options,
                              std::uint64_t deviceFreeBytes, const std::string& device,
                              const std::string& context = {});

// The frame buffer of a render size (RGBA8 on the device).
std::uint64_t cudaImageBytes(int width, int height);

// Before a frame buffer grows from `oldImageBytes` to `newImageBytes`: `heldBytes` (what the
// renderer holds, the old buffer included) less the old buffer plus the new one, against the same
// limit as planCudaMemory (deviceFreeBytes: free now, the old buffer not counted as free).
void checkCudaImage(std::uint64_t heldBytes, std::uint64_t oldImageBytes, std::uint64_t newImageBytes,
                    std::uint64_t memoryCap, std::uint64_t deviceFreeBytes, const std::string& device,
                    const std::string& context = {});

}  // namespace ll::render
