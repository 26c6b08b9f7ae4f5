#pragma once
// CpuRenderer: the ray caster on the CPU. Holds a volume, its baked transfer function and the
// empty-space skipping grid; renders frames into an ll::Image with tiles on a oneTBB arena and
// the tile body compiled for the best instruction set the CPU has (AVX-512, AVX2, or scalar).
//
//   auto vol = std::make_shared<const ll::Volume>(ll::io::readVolume(path));
//   ll::render::CpuRenderer r(vol, {.threads = 2});
//   r.setTransferFunction(tf);                       // bake + re-classify bricks (cheap)
//   auto cam = ll::render::makeViewCamera({.view = NamedView::Anterior}, r.geometry());
//   ll::Image img;
//   ll::render::FrameStats st = r.render(cam, ll::render::RenderSettings{}, img);
//
// Progressive rendering: while the view moves, render with coarseSettings(settings) (half
// resolution, double step: the image still comes back at the camera's full size, upscaled);
// when it stops, render with the full settings. render() is thread-compatible: one frame at a
// time per renderer; setTransferFunction() must not run during render(). A frame can be
// cancelled through RenderControl::cancel (checked per tile).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/math.hpp"
#include "core/names.hpp"
#include "core/progress.hpp"
#include "core/volume.hpp"
#include "lens/lens.hpp"
#include "render/cpu/lens_tables.hpp"
#include "render/cpu/step_tables.hpp"
#include "render/kernel/labeled_sampler.hpp"
#include "render/kernel/camera_setup.hpp"
#include "render/kernel/frame.hpp"
#include "render/kernel/render_params.hpp"
#include "render/kernel/skip_grid.hpp"
#include "transfer/baked_tf.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::render {

enum class SimdLevel : int { Auto = -1, Scalar = 0, Avx2 = 1, Avx512 = 2 };
const char* simdLevelName(SimdLevel s);
inline constexpr NameEntry<SimdLevel> kSimdLevelNames[] = {
    {"auto", SimdLevel::Auto}, {"scalar", SimdLevel::Scalar}, {"avx2", SimdLevel::Avx2}, {"avx512", SimdLevel::Avx512}};
// GradientMode (render_params.hpp, host-device) spelled for users.
inline constexpr NameEntry<GradientMode> kGradientModeNames[] = {{"precomputed", GradientMode::Precomputed},
                                                                 {"onthefly", GradientMode::OnTheFly}};
// The best level this build and this CPU support.
SimdLevel detectSimdLevel();

struct RenderControl {
  const std::atomic<bool>* cancel = nullptr;  // set to true to abandon the frame (checked per tile)
};

struct CpuRendererOptions {
  int threads = 0;                  // 0: all cores
  SimdLevel simd = SimdLevel::Auto; // forced level (clamped to what the CPU supports)
  GradientMode gradients = GradientMode::Precomputed;
  int brickSize = 8;                // voxels per skipping brick edge
  int coarseBricks = 4;             // bricks per edge of the octree's upper level (0: off)
  int fineBrickSize = 2;            // ray packets: finer skipping blocks inside bricks (0: off;
                                    // powers of two only, else off)
  int tileSize = 16;                // pixels per tile edge
  bool packets = true;              // AVX2 / AVX-512: plain 16-bit frames in ray packets
  // The most the volume and the renderer's own tables may take (render/cpu/footprint.hpp); the
  // constructor throws InputError, before allocating them, when they would need more.
  std::uint64_t memoryCap = kDefaultMemoryCap;
};

class CpuRenderer {
 public:
  explicit CpuRenderer(std::shared_ptr<const Volume> volume, const CpuRendererOptions& options = {});
  ~CpuRenderer();
  CpuRenderer(const CpuRenderer&) = delete;
  CpuRenderer& operator=(const CpuRenderer&) = delete;

  // Bakes the TF over the volume's value range and re-classifies the brick grid (the min-max
  // ranges stay; only the per-brick visibility flags are recomputed).
  void setTransferFunction(const TransferFunction& tf);
  const TransferFunction& transferFunction() const { return baked_.source(); }
  const BakedTf& bakedTf() const { return baked_; }

  // Renders into `out` (resized to camera.width x camera.height). worldFromModel is the model
  // pose (identity: the volume where its header puts it).
  FrameStats render(const Camera& camera, const Mat4& worldFromModel, const RenderSettings& settings, Image& out,
                    const RenderControl& control = {});
  FrameStats render(const Camera& camera, const RenderSettings& settings, Image& out,
                    const RenderControl& control = {}) {
    return render(camera, Mat4::identity(), settings, out, control);
  }

  const Volume& volume() const { return *volume_; }
  const VolumeGeometry& geometry() const { return geometry_; }
  ValueRange valueRange() const { return range_; }
  SimdLevel simdLevel() const { return simd_; }
  void setSimdLevel(SimdLevel s);
  int threads() const { return threads_; }
  const CpuRendererOptions& options() const { return options_; }
  // Share of bricks the current TF classifies as visible (for stats and tests).
  double visibleBrickShare() const;
  // Time spent building the gradient grid (0 until a shaded frame needed it), ms.
  double gradientBuildMs() const { return gradientMs_; }
  // Progress of the slow one-off work of big volumes (the gradient grid, stage "gradients", from
  // the worker threads); empty (the default): none.
  void setProgress(ProgressFn progress) { progress_ = std::move(progress); }
  // The step-corrected tables of the last frame (the lens builds its classifier from these).
  const StepTables& stepTables(float opacityExponent);
  // The same with the pre-integrated table (baked on first use after a TF change: ~0.1-1 s).
  const StepTables& preintStepTables(float opacityExponent);

  // Lenses (issue 5, docs/lens.md): an empty set renders the plain path. Cheap to change per
  // frame (the per-lens tables are rebuilt only when a lens's band, mode or factors change).
  void setLenses(const LensSet& lenses) { lensSet_ = lenses; }
  const LensSet& lenses() const { return lensSet_; }
  // Label-aware sampling of layered volumes (labeled_sampler.hpp); count == 0 turns it off.
  void setLabelBands(const LabelBandsView& labels) { labels_ = labels; }
  const LabelBandsView& labelBands() const { return labels_; }

 private:
  void buildBricks();
  void classifyBricks();
  void buildGradients();

  std::shared_ptr<const Volume> volume_;
  CpuRendererOptions options_;
  VolumeGeometry geometry_;
  ValueRange range_{};
  int threads_ = 1;
  SimdLevel simd_ = SimdLevel::Scalar;
  BakedTf baked_;
  bool haveTf_ = false;
  std::vector<StepTables> stepCache_;  // a few exponents (coarse and fine frames alternate)
  BakedTf preintBaked_;                // with the pre-integrated table, when a frame asked for it
  StepTables preintSteps_;
  std::vector<BrickRange> brickRanges_;
  std::vector<std::uint8_t> brickVisible_;
  int bx_ = 0, by_ = 0, bz_ = 0;
  std::vector<std::uint8_t> coarseFlags_;  // coarse level (skip_grid.hpp), from brickVisible_
  int cbx_ = 0, cby_ = 0, cbz_ = 0;
  std::vector<BrickRange> fineRanges_;     // options_.fineBrickSize blocks (empty when off)
  std::vector<std::uint8_t> fineFlags_;    // three levels per fine block, + 3 bytes of padding
  int fbx_ = 0, fby_ = 0, fbz_ = 0;
  std::vector<std::int16_t> gradients_;
  float gradientScale_ = 1.f;
  bool gradientHasValue_ = false;  // records carry the value too (PackedSampler)
  float gradientValueOffset_ = 0.f;
  double gradientMs_ = 0.0;
  ProgressFn progress_;
  std::vector<Rgba8> lowRes_;
  LensSet lensSet_;
  LensTables lensTables_;
  LabelBandsView labels_;
  struct Arena;
  std::unique_ptr<Arena> arena_;
};

// Upscales a w x h RGBA8 buffer bilinearly into `out` (its size is the target size).
void upscaleBilinear(const Rgba8* src, int w, int h, Image& out);

}  // namespace ll::render
