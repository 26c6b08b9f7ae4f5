// The CUDA renderer's device memory plan (cuda_memory.hpp). It mirrors what cuda_renderer.cu
// allocates (Impl: voxels, volumeArray, gradients, gradientArray, brickRanges, brickVisible,
// bakedPrefix, tableCache, lensDevice, fadedDevice, counters, image): keep the two together.
#include "render/cuda/cuda_memory.hpp"

#include <algorithm>

#include "lens/lens.hpp"
#include "render/common/brick_grid.hpp"
#include "render/kernel/skip_grid.hpp"
#include "transfer/tf_table.hpp"

namespace ll::render {

namespace {

// Step-corrected tables the renderer keeps at once (Impl::tablesFor keeps the last 4 exponents).
constexpr std::uint64_t kCachedTableSets = 4;

std::string limitText(std::uint64_t cap) {
  return "the memory cap of " + formatBytes(cap) + " (--mem-cap-gib)";
}

// Throws when `e` is over the cap (if set) or the device's free memory, naming the tighter one.
void checkLimit(const MemoryEstimate& e, const std::string& task, std::uint64_t cap, std::uint64_t deviceFree,
                const std::string& device, const std::string& context) {
  if (cap > 0 && cap <= deviceFree)
    checkMemoryLimit(e, cap, task, limitText(cap), context);
  else
    checkMemoryLimit(e, deviceFree, task, "the " + formatBytes(deviceFree) + " free on " + device, context,
                     "device memory");
}

}  // namespace

MemoryEstimate cudaMemoryEstimate(Dims dims, VoxelType type, const CudaRendererOptions& o) {
  const std::uint64_t n = std::uint64_t(std::max<std::int64_t>(dims.count(), 0));
  // int32 volumes go up as float32 (same size); the others as stored.
  const std::uint64_t volume = n * voxelSize(type == VoxelType::Int32 ? VoxelType::Float32 : type);
  const bool texture = o.storage == CudaVolumeStorage::Texture;
  const bool precomputed = o.gradients == GradientMode::Precomputed;
  const std::uint64_t gradients = precomputed ? n * 4 * sizeof(std::int16_t) : 0;
  const int B = std::max(o.brickSize, 2);  // as Impl's constructor clamps it
  const std::uint64_t bricks = std::uint64_t(blockCount(int(dims.x), B)) *
                               std::uint64_t(blockCount(int(dims.y), B)) *
                               std::uint64_t(blockCount(int(dims.z), B));
  // Ranges and the context's flags, plus one flag grid per lens and for the faded context.
  const std::uint64_t brickBytes = bricks * (sizeof(BrickRange) + 1) + bricks * (kMaxLenses + 1);
  // A device table: entries and the opacity prefix (size + 1); one set per cached exponent, per
  // lens and for the faded context, and the baked table's prefix for the brick flags.
  const std::uint64_t E = kCudaMaxTableEntries;
  const std::uint64_t table = E * sizeof(Rgbaf) + (E + 1) * sizeof(std::int32_t);
  const std::uint64_t tables = (kCachedTableSets + kMaxLenses + 1) * table + (E + 1) * sizeof(std::int32_t) +
                               3 * sizeof(unsigned long long);  // the per-frame counters
  return MemoryEstimate{{{"volume", volume},
                         {"volume texture", texture ? volume : 0},
                         {"gradients", gradients},
                         {"gradient texture", texture ? gradients : 0},
                         {"skipping bricks", brickBytes},
                         {"tables", tables}}};
}

CudaMemoryPlan planCudaMemory(Dims dims, VoxelType type, const CudaRendererOptions& options,
                              std::uint64_t deviceFreeBytes, const std::string& device,
                              const std::string& context) {
  CudaMemoryPlan p;
  p.gradients = options.gradients;
  p.estimate = cudaMemoryEstimate(dims, type, options);
  const std::uint64_t limit =
      options.memoryCap > 0 ? std::min(options.memoryCap, deviceFreeBytes) : deviceFreeBytes;
  if (p.gradients == GradientMode::Precomputed && p.estimate.total() > limit) {
    CudaRendererOptions onTheFly = options;
    onTheFly.gradients = GradientMode::OnTheFly;
    const MemoryEstimate e = cudaMemoryEstimate(dims, type, onTheFly);
    if (e.total() <= limit) {
      p.estimate = e;
      p.gradients = GradientMode::OnTheFly;
    }
  }
  checkLimit(p.estimate, "rendering on the GPU", options.memoryCap, deviceFreeBytes, device, context);
  return p;
}

std::uint64_t cudaImageBytes(int width, int height) {
  return std::uint64_t(std::max(width, 0)) * std::uint64_t(std::max(height, 0)) * 4;
}

void checkCudaImage(std::uint64_t heldBytes, std::uint64_t oldImageBytes, std::uint64_t newImageBytes,
                    std::uint64_t memoryCap, std::uint64_t deviceFreeBytes, const std::string& device,
                    const std::string& context) {
  if (newImageBytes <= oldImageBytes) return;  // the buffer only grows (DeviceArray::resize)
  const std::uint64_t rest = heldBytes > oldImageBytes ? heldBytes - oldImageBytes : 0;
  // The device limit: what is free now plus the old buffer, which the resize frees first; the
  // renderer's other buffers are already allocated, so only the image has to fit in it.
  const std::uint64_t freeForImage = deviceFreeBytes + oldImageBytes;
  if (memoryCap > 0)
    checkMemoryLimit(MemoryEstimate{{{"volume, gradients and tables", rest}, {"image", newImageBytes}}},
                     memoryCap, "rendering on the GPU", limitText(memoryCap), context);
  checkMemoryLimit(MemoryEstimate{{{"image", newImageBytes}}}, freeForImage, "the frame buffer",
                   "the " + formatBytes(freeForImage) + " free on " + device, context, "device memory");
}

}  // namespace ll::render
