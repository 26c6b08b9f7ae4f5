#pragma once
// CudaRenderer: the ray caster on an NVIDIA GPU, a render::Renderer (render/common/renderer.hpp)
// as CpuRenderer is, with the same kernel (render/kernel/march.hpp: sampling, classification, Phong, compositing exist once); this
// backend only uploads the data and launches one thread per pixel around it.
//
//   std::string why;
//   if (!ll::render::cudaAvailable(&why)) { /* fall back to CpuRenderer; print why */ }
//   ll::render::CudaRenderer r(vol);                 // uploads the volume, builds bricks on the GPU
//   r.setTransferFunction(tf);                       // bakes on the host, uploads the tables
//   ll::render::FrameStats st = r.render(cam, settings, img);   // st.ms: kernel time (CUDA events)
//
// This header is host-only C++ (no CUDA types): it compiles with g++ in builds without CUDA, where
// cudaAvailable() returns false ("built without CUDA") and the constructor throws CudaError.
//
// Device data (owned by the renderer, uploaded once per volume / per TF):
//   volume     linear memory, typed as stored (software trilinear: the same code as the CPU, so
//              images agree with the CPU's), or a 3D texture with hardware trilinear filtering
//              (CudaVolumeStorage::Texture: faster fetches, 9-bit filter weights, so not for parity)
//   gradients  none (on the fly: 6 more trilinear fetches per shaded sample, default) or the
//              precomputed int16 x 4 grid (GradientMode::Precomputed, as the CPU's)
//   bricks     min-max ranges per brick (built on the GPU) + per-TF visibility flags
//   tables     the step-corrected TF tables (and per-band tables for the lens), per exponent
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/image.hpp"
#include "core/math.hpp"
#include "core/volume.hpp"
#include "lens/lens.hpp"
#include "core/names.hpp"
#include "render/common/renderer.hpp"
#include "render/kernel/frame.hpp"
#include "render/kernel/labeled_sampler.hpp"
#include "render/kernel/render_params.hpp"
#include "transfer/baked_tf.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::render {

// A CUDA runtime failure (no device, out of memory, launch error). Not an InputError: the CLI
// reports it and falls back to the CPU where it can.
class CudaError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// True when this build has the CUDA backend and at least one device answers. Otherwise false
// and *why (if given) says which: "built without CUDA (LAYERLENS_CUDA=OFF)", "no CUDA device:
// CUDA driver version is insufficient for CUDA runtime version", "no CUDA device: 0 devices".
bool cudaAvailable(std::string* why = nullptr);

struct CudaDeviceInfo {
  int device = 0;
  std::string name;
  int computeMajor = 0, computeMinor = 0;
  int multiprocessors = 0;
  std::size_t globalMemoryBytes = 0;
  int l2CacheBytes = 0;
  double memoryBandwidthGBs = 0.0;  // 2 * bus width * memory clock (theoretical peak)
};
// Fills `info` for `device`; false (and *why) when it cannot be queried.
bool cudaDeviceInfo(int device, CudaDeviceInfo& info, std::string* why = nullptr);

enum class CudaVolumeStorage : int { Linear = 0, Texture = 1 };
const char* cudaVolumeStorageName(CudaVolumeStorage s);
inline constexpr NameEntry<CudaVolumeStorage> kCudaVolumeStorageNames[] = {{"linear", CudaVolumeStorage::Linear},
                                                                           {"texture", CudaVolumeStorage::Texture}};

struct CudaRendererOptions {
  int device = 0;
  // On the fly by default on the GPU: the CT (14 MB int16) then stays in L2 with nothing else,
  // while the precomputed grid (8 bytes per voxel, 4x the volume) would not fit; see docs/cuda.md.
  GradientMode gradients = GradientMode::OnTheFly;
  CudaVolumeStorage storage = CudaVolumeStorage::Linear;
  int brickSize = 8;             // voxels per skipping brick edge (as the CPU's)
  int blockW = 8, blockH = 8;    // threads per block, one per pixel: 2 warps of 8 x 4 pixels (compact)
  bool countSamples = true;      // per-warp sums of samples/skipped/shaded into FrameStats
  // The most device memory the renderer may take (bytes; 0: no cap, only the device's free memory;
  // `--mem-cap-gib`, as CpuRendererOptions::memoryCap). What it allocates is computed first
  // (cuda_memory.hpp): over min(cap, free) precomputed gradients fall back to on the fly, and
  // the rest is refused with an InputError naming the bytes, before anything is allocated.
  std::uint64_t memoryCap = 0;
};

// Where the time of the last frame went (ms). FrameStats::ms is kernelMs.
struct CudaFrameTiming {
  double kernelMs = 0.0;    // the ray-casting kernel alone, CUDA events around the launch
  double tablesMs = 0.0;    // TF table upload, when the step or the TF changed (host clock)
  double downloadMs = 0.0;  // image device -> host (and upscale when coarse), host clock
  double totalMs = 0.0;     // the whole render() call, host clock
};

class CudaRenderer final : public Renderer {
 public:
  // Picks options.device, uploads the volume and builds the brick ranges. Throws CudaError when
  // there is no device (check cudaAvailable() first) or a CUDA call fails, and InputError when its
  // buffers would not fit (field "memory": over options.memoryCap; "device memory": over the
  // device's free memory), before allocating them.
  explicit CudaRenderer(std::shared_ptr<const Volume> volume, const CudaRendererOptions& options = {});
  ~CudaRenderer() override;
  CudaRenderer(const CudaRenderer&) = delete;
  CudaRenderer& operator=(const CudaRenderer&) = delete;

  // Bakes the TF over the volume's value range (as CpuRenderer) and re-classifies the bricks on
  // the device.
  void setTransferFunction(const TransferFunction& tf) override;
  const TransferFunction& transferFunction() const override;
  const BakedTf& bakedTf() const;

  // Lenses (render/kernel/lens_classifier.hpp): each lens's TF is baked once here (and again
  // when the TF changes); frames then use the LensClassifier. An empty set: the plain TF path.
  void setLenses(const LensSet& lenses) override;
  const LensSet& lenses() const override;
  // Label-aware sampling for layered volumes (render/kernel/labeled_sampler.hpp); count 0 turns
  // it off. Integer volumes only (uint8, int16, uint16); other types ignore it.
  void setLabelBands(const LabelBandsView& bands) override;
  const LabelBandsView& labelBands() const override;

  // Renders into `out` (resized to camera.width x camera.height), as CpuRenderer::render.
  FrameStats render(const Camera& camera, const Mat4& worldFromModel, const RenderSettings& settings, Image& out,
                    const RenderControl& control = {}) override;
  using Renderer::render;

  // --- viewer hook: frames straight into an OpenGL pixel buffer, no round trip to the host ---
  // Registers the GL pixel-unpack buffer `glBuffer` (GLuint; at least width * height * 4 bytes,
  // RGBA8, row 0 at the top as Image) with cudaGraphicsGLRegisterBuffer. Needs the GL context
  // current on the calling thread and a CUDA device that drives that context. False + *why when
  // the build has no GL headers or the registration fails.
  bool attachGlPixelBuffer(unsigned int glBuffer, int width, int height, std::string* why = nullptr);
  void detachGlPixelBuffer();
  bool hasGlPixelBuffer() const;
  // Renders into the attached buffer (camera.width x camera.height must match it; coarse frames
  // are upscaled on the device). The viewer then uploads it to its texture with
  // glTexSubImage2D from the bound PBO (a GPU-side copy).
  FrameStats renderToGlPixelBuffer(const Camera& camera, const Mat4& worldFromModel, const RenderSettings& settings);

  const Volume& volume() const override;
  const VolumeGeometry& geometry() const override;
  ValueRange valueRange() const override;
  const CudaRendererOptions& options() const;
  const CudaDeviceInfo& deviceInfo() const;
  const CudaFrameTiming& lastTiming() const;
  double uploadMs() const;          // volume upload + brick build (constructor), host clock
  double gradientBuildMs() const override;   // precomputed gradients on the device (0 until needed)
  double visibleBrickShare() const override;
  std::size_t deviceBytes() const;  // device memory this renderer holds
  std::size_t memoryBytes() const override { return deviceBytes(); }
  std::string backendName() const override { return "cuda"; }
  std::string isaName() const override;      // "sm_90": the device's compute capability
  int threads() const override { return 1; }
  std::string description() const override;  // "cuda NVIDIA H100 80GB HBM3"

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace ll::render
