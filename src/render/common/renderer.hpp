#pragma once
// Renderer: what every front end (the CLI, the viewer, the benchmarks, the Python package) holds
// and draws with, implemented by the CPU backend (render/cpu/cpu_renderer.hpp) and the CUDA
// backend (render/cuda/cuda_renderer.hpp); both run the one kernel (render/kernel).
//
//   std::unique_ptr<ll::render::Renderer> r = std::make_unique<ll::render::CpuRenderer>(vol);
//   r->setTransferFunction(tf);
//   r->setLenses(lenses);                       // empty: the plain path
//   ll::render::FrameStats st = r->render(camera, settings, image);
//
// A backend is made with its own options (threads and ISA; device and volume storage); after
// that the calls are the same. render() runs one frame at a time per renderer; the setters must
// not run during render().
#include <atomic>
#include <cstddef>
#include <string>

#include "core/image.hpp"
#include "core/math.hpp"
#include "core/progress.hpp"
#include "core/volume.hpp"
#include "lens/lens.hpp"
#include "render/kernel/camera_setup.hpp"
#include "render/kernel/labeled_sampler.hpp"
#include "render/kernel/render_params.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::render {

struct RenderControl {
  const std::atomic<bool>* cancel = nullptr;  // set to true to abandon the frame (checked per tile / launch)
};

class Renderer {
 public:
  virtual ~Renderer() = default;

  // Bakes the TF over the volume's value range and re-classifies the brick grid.
  virtual void setTransferFunction(const TransferFunction& tf) = 0;
  virtual const TransferFunction& transferFunction() const = 0;
  // Lenses (docs/lens.md): an empty set renders the plain path. Cheap to change per frame.
  virtual void setLenses(const LensSet& lenses) = 0;
  virtual const LensSet& lenses() const = 0;
  // Label-aware sampling of layered volumes (labeled_sampler.hpp); count == 0 turns it off.
  virtual void setLabelBands(const LabelBandsView& labels) = 0;
  virtual const LabelBandsView& labelBands() const = 0;
  // Progress of slow one-off work (the gradient grid of a big volume); backends without any
  // ignore it.
  virtual void setProgress(ProgressFn) {}

  // Renders into `out` (resized to camera.width x camera.height). worldFromModel is the model
  // pose (identity: the volume where its header puts it). FrameStats::ms: the frame's wall time
  // on the CPU, the kernel's time (CUDA events) on the GPU.
  virtual FrameStats render(const Camera& camera, const Mat4& worldFromModel, const RenderSettings& settings, Image& out,
                            const RenderControl& control = {}) = 0;
  FrameStats render(const Camera& camera, const RenderSettings& settings, Image& out, const RenderControl& control = {}) {
    return render(camera, Mat4::identity(), settings, out, control);
  }

  virtual const Volume& volume() const = 0;
  virtual const VolumeGeometry& geometry() const = 0;
  virtual ValueRange valueRange() const = 0;
  // Share of bricks the current TF classifies as visible.
  virtual double visibleBrickShare() const = 0;
  // Time spent building the gradient grid (0 until a shaded frame needed it), ms.
  virtual double gradientBuildMs() const = 0;
  // Blocks until work a backend does in the background for later frames (the CPU's gradient
  // grid of a big volume) is done; benchmarks call it so that they time the steady frames.
  virtual void waitForGradients() {}
  // Memory the renderer holds, bytes: host memory on the CPU (the volume included), device
  // memory on the GPU.
  virtual std::size_t memoryBytes() const = 0;
  // "cpu" or "cuda".
  virtual std::string backendName() const = 0;
  // The instruction set the frames run: "scalar", "avx2", "avx512" on the CPU; "sm_90" on the GPU.
  virtual std::string isaName() const = 0;
  // Host threads that render (the CPU's tile threads; 1 for the GPU's launching thread).
  virtual int threads() const = 0;
  // One line for logs and the viewer: "cpu avx512, 2 threads", "cuda NVIDIA H100 80GB HBM3".
  virtual std::string description() const = 0;
};

}  // namespace ll::render
