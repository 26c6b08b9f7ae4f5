#pragma once
// The coarse frame's upscale (progressive rendering, --downsample): the CPU backend and the CUDA
// backend's host path use this; the CUDA GL path runs the same formula on the device
// (cuda_kernels.cuh, upscaleKernel).
#include "core/image.hpp"

namespace ll::render {

// Upscales a w x h RGBA8 buffer bilinearly into `out` (its size is the target size).
void upscaleBilinear(const Rgba8* src, int w, int h, Image& out);

}  // namespace ll::render
