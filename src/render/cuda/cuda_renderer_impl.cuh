#pragma once
// CudaRenderer's state (device side). Shared by cuda_renderer.cu (upload, tables, launch) and
// cuda_gl_interop.cu (the viewer's pixel buffer), nothing else includes it.
#include <cuda_runtime.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lens/lens.hpp"
#include "render/common/lens_tables.hpp"
#include "render/common/step_tables.hpp"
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
  void upload(const StepTables& st, cudaStream_t s) { upload(st.view(), st.range(), s); }
  void upload(const TfTableView& v, const OpacityRangeView& r, cudaStream_t s);
};

// The context tables of one opacity exponent (host copy for the lens tables, device copy).
struct TableSet {
  float exponent = -1.f;
  StepTables host;
  DeviceTable device;
};

// One lens's tables on the device, uploaded from the host LensTables (the CPU's own lens code)
// when its key (band, mode, factors, step) changes; moving or resizing a lens uploads nothing.
struct DeviceLensTable {
  int band = -1;
  LensMode mode = LensMode::Select;
  float boost = 0.f, xray = 0.f, fade = 1.f, exponent = -1.f;
  DeviceTable table;
  DeviceArray<std::uint8_t> bricks;
  ClassTable view;  // device pointers
  void upload(const ClassTable& host, std::size_t brickCount, cudaStream_t s);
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
  VoxelType deviceType = VoxelType::UInt8;  // as stored, except int32 -> float32 (fewer kernels)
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
  LensTables lensTables;                 // host side, shared with the CPU backend
  std::vector<BrickRange> brickRangesHost;
  cuda::DeviceLensTable lensDevice[kMaxLenses];
  cuda::DeviceLensTable fadedDevice;     // the faded context (contextFade != 1)
  LabelBandsView labelBands;             // count 0: plain trilinear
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
  std::string context;      // the volume's path, for the memory refusals
  std::string deviceLabel;  // "CUDA device 0 (NVIDIA H100 80GB HBM3)"

  Impl(std::shared_ptr<const Volume> v, const CudaRendererOptions& o);
  ~Impl();
  void uploadVolume();
  void buildBricks();
  void classifyBricks();
  void buildGradients();
  void invalidateLenses();
  // The lens classifier with device pointers for this frame (uploads changed lens tables).
  LensClassifier lensClassifier(const cuda::TableSet& ts, const Camera& camera);
  const cuda::TableSet& tablesFor(float exponent);
  // Renders one frame into `target` (device, renderWidth x renderHeight RGBA8). Times the kernel
  // with CUDA events; fills stats (not ms/width/height).
  FrameStats launch(const FrameParams& frame, uchar4* target);
  // Grows the frame buffer to width x height, refused (cuda_memory.hpp checkCudaImage) when the
  // larger buffer would not fit; the renderer keeps the old one then.
  void reserveImage(int width, int height);
  std::size_t heldBytes() const;  // device memory held (CudaRenderer::deviceBytes)
  // Upscales src (w x h, device) into dst (W x H, device): the coarse frames of the GL path.
  void upscale(const uchar4* src, int w, int h, uchar4* dst, int W, int H);
};

}  // namespace ll::render
