#pragma once
// The CUDA launch code around the one kernel (render/kernel/march.hpp). Everything a sample does
// (trilinear fetch, label-aware fetch, classification, lens, Phong, Eq. 3 compositing, early ray
// termination, brick skipping) is the shared LL_HD code; this file holds only
//   - the __global__ entry: one thread per pixel, a warp-level sum of the sample counters;
//   - the texture sampler (hardware trilinear; an alternative fetch, not used for parity);
//   - one-off preparation kernels (brick min-max, precomputed gradients, brick flags, upscale),
//     which mirror CpuRenderer's host loops voxel for voxel (same formulas, same double math).
#include <cuda_runtime.h>

#include <cstdint>

#include "render/cuda/cuda_renderer_impl.cuh"
#include "render/kernel/march.hpp"
#include "render/kernel/sampler.hpp"
#include "render/kernel/volume_prep.hpp"

namespace ll::render::cuda {

// One thread per pixel. Parameters live in the constant bank (__grid_constant__: the kernel
// takes their addresses, e.g. the classifier's per-ray object points at it, without a per-thread
// copy to local memory). The block is 2-D (blockW x blockH, a multiple of 32 threads): a warp
// covers a compact pixel patch, so its rays stay close and fetch the same cache lines.
template <class Sampler, class Classifier>
__global__ void __launch_bounds__(256) rayCastKernel(const __grid_constant__ FrameParams f,
                                                     const __grid_constant__ Sampler sampler,
                                                     const __grid_constant__ Classifier classifier,
                                                     const __grid_constant__ SkipGridView grid,
                                                     uchar4* __restrict__ out, Counters* __restrict__ counters) {
  const int x = int(blockIdx.x * blockDim.x + threadIdx.x);
  const int y = int(blockIdx.y * blockDim.y + threadIdx.y);
  RayResult r;
  if (x < f.renderWidth && y < f.renderHeight) {
    Rgbaf c = renderPixel(f, sampler, classifier, grid, x, y, &r);
    out[std::size_t(y) * std::size_t(f.renderWidth) + std::size_t(x)] =
        make_uchar4(unitToByte(c.r), unitToByte(c.g), unitToByte(c.b), unitToByte(c.a));  // as the CPU tiles
  }
  if (counters != nullptr) {
    // Every lane reaches this point (no early return above), so the full-mask reduction is safe.
    unsigned s = __reduce_add_sync(0xffffffffu, r.samples);
    unsigned k = __reduce_add_sync(0xffffffffu, r.skipped);
    unsigned h = __reduce_add_sync(0xffffffffu, r.shaded);
    if (((threadIdx.y * blockDim.x + threadIdx.x) & 31u) == 0u) {
      atomicAdd(&counters->samples, (unsigned long long)s);
      atomicAdd(&counters->skipped, (unsigned long long)k);
      atomicAdd(&counters->shaded, (unsigned long long)h);
    }
  }
}

// Hardware-filtered sampler over a 3D texture (unnormalized coordinates, clamp addressing, linear
// filtering). Texel centres sit at i + 0.5, hence the offset; clamping to the edge texel equals the
// software sampler's clamp of p to [0, n-1]. The filter weights have 8 fractional bits, so values
// differ slightly from TrilinearSampler: faster, but not the parity path.
template <bool PrecomputedGradients>
struct TextureSampler {
  using Value = float;
  cudaTextureObject_t tex = 0;
  float toStored = 1.f;  // normalized-float reads return stored / max(T)
  float slope = 1.f, intercept = 0.f;
  Mat3f modelGradFromVoxelGrad;
  cudaTextureObject_t gradTex = 0;  // int16 x 4 normalized: g / 32767
  float gradScale = 1.f;            // 32767 * the grid's scale

  __device__ __forceinline__ float stored(Vec3f p) const {
    return tex3D<float>(tex, p.x + 0.5f, p.y + 0.5f, p.z + 0.5f) * toStored;
  }
  __device__ __forceinline__ float sample(Vec3f p) const { return stored(p) * slope + intercept; }
  __device__ __forceinline__ Vec3f gradient(Vec3f p) const {
    if constexpr (PrecomputedGradients) {
      float4 g = tex3D<float4>(gradTex, p.x + 0.5f, p.y + 0.5f, p.z + 0.5f);
      return Vec3f{g.x, g.y, g.z} * gradScale;
    } else {
      // Central differences of the filtered field, h = 1 voxel (as TrilinearSampler::gradient).
      Vec3f g{stored(Vec3f{p.x + 1.f, p.y, p.z}) - stored(Vec3f{p.x - 1.f, p.y, p.z}),
              stored(Vec3f{p.x, p.y + 1.f, p.z}) - stored(Vec3f{p.x, p.y - 1.f, p.z}),
              stored(Vec3f{p.x, p.y, p.z + 1.f}) - stored(Vec3f{p.x, p.y, p.z - 1.f})};
      return modelGradFromVoxelGrad.apply(g * (0.5f * slope));
    }
  }
};

// ---- preparation kernels (once per volume / per TF) ----

__global__ inline void classifyBricksKernel(const BrickRange* __restrict__ ranges, int n, OpacityRangeView range,
                                            std::uint8_t* __restrict__ visible) {
  const int i = int(blockIdx.x * blockDim.x + threadIdx.x);
  if (i < n) visible[i] = range.any(ranges[i].lo, ranges[i].hi) ? 1 : 0;
}

struct Mat3d {
  double m[3][3];
};

// Pass 1: the largest |component| (non-negative doubles order like their bit patterns).
template <class T>
__global__ void gradientMaxKernel(const T* __restrict__ d, int nx, int ny, int nz, Mat3d G, double slope,
                                  unsigned long long* __restrict__ maxBits) {
  const std::int64_t n = std::int64_t(nx) * ny * nz;
  double m = 0.0;
  for (std::int64_t i = std::int64_t(blockIdx.x) * blockDim.x + threadIdx.x; i < n;
       i += std::int64_t(gridDim.x) * blockDim.x) {
    const int x = int(i % nx), y = int((i / nx) % ny), z = int(i / (std::int64_t(nx) * ny));
    double g[3];
    voxelGradient(d, nx, ny, nz, x, y, z, G.m, slope, g);  // volume_prep.hpp, as the CPU
    m = fmax(m, fmax(fabs(g[0]), fmax(fabs(g[1]), fabs(g[2]))));
  }
  for (int o = 16; o > 0; o >>= 1) m = fmax(m, __shfl_down_sync(0xffffffffu, m, o));
  if ((threadIdx.x & 31u) == 0u) atomicMax(maxBits, (unsigned long long)__double_as_longlong(m));
}

// Pass 2: quantize to int16 with q = 32767 / max (lround: half away from zero, as std::lround).
template <class T>
__global__ void gradientQuantizeKernel(const T* __restrict__ d, int nx, int ny, int nz, Mat3d G, double slope,
                                       double q, std::int16_t* __restrict__ out) {
  const std::int64_t n = std::int64_t(nx) * ny * nz;
  for (std::int64_t i = std::int64_t(blockIdx.x) * blockDim.x + threadIdx.x; i < n;
       i += std::int64_t(gridDim.x) * blockDim.x) {
    const int x = int(i % nx), y = int((i / nx) % ny), z = int(i / (std::int64_t(nx) * ny));
    double g[3];
    voxelGradient(d, nx, ny, nz, x, y, z, G.m, slope, g);  // volume_prep.hpp, as the CPU
    short4 o = make_short4(short(llround(g[0] * q)), short(llround(g[1] * q)), short(llround(g[2] * q)), 0);
    reinterpret_cast<short4*>(out)[i] = o;
  }
}

// Bilinear upscale of a coarse frame (as upscaleBilinear in cpu_renderer.cpp), for the GL path.
__global__ inline void upscaleKernel(const uchar4* __restrict__ src, int w, int h, uchar4* __restrict__ dst, int W,
                                     int H) {
  const int x = int(blockIdx.x * blockDim.x + threadIdx.x), y = int(blockIdx.y * blockDim.y + threadIdx.y);
  if (x >= W || y >= H) return;
  const float sx = float(w) / float(W), sy = float(h) / float(H);
  const float fy = kclamp((float(y) + 0.5f) * sy - 0.5f, 0.f, float(h - 1));
  const float fx = kclamp((float(x) + 0.5f) * sx - 0.5f, 0.f, float(w - 1));
  const int y0 = int(fy), y1 = kmini(y0 + 1, h - 1), x0 = int(fx), x1 = kmini(x0 + 1, w - 1);
  const float ty = fy - float(y0), tx = fx - float(x0);
  const uchar4 a = src[y0 * w + x0], b = src[y0 * w + x1], c = src[y1 * w + x0], e = src[y1 * w + x1];
  auto mix = [&](unsigned char p, unsigned char q, unsigned char r, unsigned char s) {
    float top = float(p) + (float(q) - float(p)) * tx, bot = float(r) + (float(s) - float(r)) * tx;
    return static_cast<unsigned char>(top + (bot - top) * ty + 0.5f);
  };
  dst[y * W + x] = make_uchar4(mix(a.x, b.x, c.x, e.x), mix(a.y, b.y, c.y, e.y), mix(a.z, b.z, c.z, e.z),
                               mix(a.w, b.w, c.w, e.w));
}

}  // namespace ll::render::cuda
