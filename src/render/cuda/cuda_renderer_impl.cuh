#pragma once
// CudaRenderer's state (device side). Shared by cuda_renderer.cu (upload, tables, launch) and
// cuda_gl_interop.cu (the viewer's pixel buffer), nothing else includes it.
#include <cuda_runtime.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "lens/lens.hpp"
#include "render/cpu/step_tables.hpp"
#include "render/cuda/cuda_renderer.hpp"
#include "render/cuda/cuda_support.cuh"
#include "render/kernel/classifier.hpp"
#include "render/kernel/labeled_sampler.hpp"
#include "render/kernel/lens_classifier.hpp"
#include "render/kernel/skip_grid.hpp"
#include "transfer/baked_tf.hpp"

namespace ll::render {

namespace cuda {

// One step-corrected table on the device (entries + the "any opacity" prefix), built from the
// host's StepTables (the same correction code as the CPU's).
struct DeviceTable {
  DeviceArray<Rgbaf> entries;
  DeviceArray<std::int32_t> prefix;
  TfTableView view;        // device pointers; no per-band or pre-integrated tables
  OpacityRangeView range;  // device pointers
  void upload(const StepTables& st, cudaStream_t s);
};

// The tables of one opacity exponent: the context table and, with lenses, one per lens.
struct TableSet {
  float exponent = -1.f;
  DeviceTable context;        // the plain TF (no lens, or outside every lens with fade 1)
  DeviceTable faded;          // the faded context (lenses with contextFade != 1)
  DeviceTable inside[kMaxLenses];
  bool hasFaded = false;
  int lensCount = 0;
};

struct Counters {
  unsigned long long samples, skipped, shaded;
};

}  // namespace cuda

struct CudaRenderer::Impl {
  std::shared_ptr<const Volume> volume;
  CudaRendererOptions options;
  CudaDeviceInfo device;
  VolumeGeometry geometry;
  ValueRange range{};
  cudaStream_t stream = nullptr;
  cudaEvent_t evStart = nullptr, evStop = nullptr;

  // Volume: linear (always; the brick and gradient builds read it) and optionally a texture.
  cuda::DeviceArray<unsigned char> voxels;
  cudaArray_t volumeArray = nullptr;
  cudaTextureObject_t volumeTex = 0;
  float texToStored = 1.f;  // normalized-float texture reads back stored / max(T)
  Mat3f modelGradFromVoxelGrad;

  // Precomputed gradients (int16 x 4, model frame), lazily built, and their texture.
  cuda::DeviceArray<std::int16_t> gradients;
  float gradientScale = 1.f;
  cudaArray_t gradientArray = nullptr;
  cudaTextureObject_t gradientTex = 0;
  double gradientMs = 0.0;

  // Skipping: min-max ranges per brick and the context TF's visibility flags.
  cuda::DeviceArray<BrickRange> brickRanges;
  cuda::DeviceArray<std::uint8_t> brickVisible;
  cuda::DeviceArray<std::int32_t> bakedPrefix;  // of the unscaled baked table (brick flags)
  std::vector<std::uint8_t> brickVisibleHost;
  int bx = 0, by = 0, bz = 0;

  // Transfer function, lenses, label-aware sampling.
  BakedTf baked;
  bool haveTf = false;
  LensSet lenses;
  std::vector<BakedTf> lensBaked;  // per lens: lensTransferFunction(tf, lens)
  BakedTf fadedBaked;              // fadedTransferFunction(tf, contextFade) when fade != 1
  LabelBandsView labelBands;       // count 0: plain trilinear
  std::vector<std::unique_ptr<cuda::TableSet>> tableCache;  // a few exponents (coarse/fine alternate)

  // Frame buffers.
  cuda::DeviceArray<uchar4> image;     // renderWidth x renderHeight
  cuda::DeviceArray<cuda::Counters> counters;
  std::vector<Rgba8> lowRes;

  // OpenGL interop (cuda_gl_interop.cu).
  cudaGraphicsResource_t glResource = nullptr;
  int glWidth = 0, glHeight = 0;

  CudaFrameTiming timing;
  double uploadMs = 0.0;

  Impl(std::shared_ptr<const Volume> v, const CudaRendererOptions& o);
  ~Impl();
  void uploadVolume();
  void buildBricks();
  void classifyBricks();
  void buildGradients();
  void rebakeLenses();
  const cuda::TableSet& tablesFor(float exponent);
  // Renders one frame into `target` (device, renderWidth x renderHeight RGBA8). Times the kernel
  // with CUDA events; fills stats (not ms/width/height).
  FrameStats launch(const FrameParams& frame, uchar4* target);
  // Upscales src (w x h, device) into dst (W x H, device): the coarse frames of the GL path.
  void upscale(const uchar4* src, int w, int h, uchar4* dst, int W, int H);
};

}  // namespace ll::render
