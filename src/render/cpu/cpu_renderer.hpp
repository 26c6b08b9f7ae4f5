#pragma once
// CpuRenderer: the ray caster on the CPU, a render::Renderer (render/common/renderer.hpp). Holds
// a volume, its baked transfer function and the empty-space skipping grid; renders frames into
// an ll::Image with tiles on a oneTBB arena and the tile body compiled for the instruction set
// resolveIsa() picks (render/cpu/isa.hpp: --isa, LAYERLENS_ISA, else the best the CPU has).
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
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/image.hpp"
#include "core/math.hpp"
#include "core/names.hpp"
#include "core/progress.hpp"
#include "core/volume.hpp"
#include "lens/lens.hpp"
#include "render/common/lens_tables.hpp"
#include "render/common/renderer.hpp"
#include "render/common/skip_flags.hpp"
#include "render/common/step_tables.hpp"
#include "render/cpu/isa.hpp"
#include "render/kernel/labeled_sampler.hpp"
#include "render/kernel/camera_setup.hpp"
#include "render/kernel/frame.hpp"
#include "render/kernel/render_params.hpp"
#include "render/kernel/skip_grid.hpp"
#include "transfer/baked_tf.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::render {

namespace detail {
struct TileJob;
}

// GradientMode (render_params.hpp, host-device) spelled for users.
inline constexpr NameEntry<GradientMode> kGradientModeNames[] = {{"precomputed", GradientMode::Precomputed},
                                                                 {"onthefly", GradientMode::OnTheFly}};

// Where the precomputed gradients live (options().gradients == Precomputed; docs/render.md,
// "Memory and big volumes"). Auto picks the first that fits the memory budget:
//   Records  int16 x 4 a voxel (8 bytes: the gradient and the value, what the ray packets read),
//   Compact  int8 x 3 + a shared exponent a voxel (4 bytes: the gradient only, 7 bits relative
//            to its own length; sampler.hpp CompactGradientSampler),
//   None     no grid: gradients on the fly (TrilinearSampler) for every frame.
enum class GradientStorage : int { Auto = -1, Records = 0, Compact = 1, None = 2 };
const char* gradientStorageName(GradientStorage s);

// The memory budget of the renderer's own data (gradients, skipping grids, tables) when no cap is
// given: the volume's bytes + 128 MiB, so that the process peaks at about twice the volume, but
// never less than 768 MiB, so that clinical-size volumes keep the 8-byte records and the packets.
std::uint64_t defaultRendererBudget(std::uint64_t volumeBytes);
// What the plan sets aside for the TF tables and the frame buffer (a few MiB in practice).
inline constexpr std::uint64_t kRendererTableAllowance = std::uint64_t(16) << 20;
// Bytes a gradient grid of `storage` takes for `voxels` voxels (0 for None and Auto).
std::uint64_t gradientGridBytes(GradientStorage storage, std::int64_t voxels);

struct CpuRendererOptions {
  int threads = 0;                  // 0: all cores
  SimdLevel simd = SimdLevel::Auto; // Auto: LAYERLENS_ISA, else the best; resolveIsa() (isa.hpp)
                                    // refuses a level the CPU or the build lacks
  GradientMode gradients = GradientMode::Precomputed;
  int brickSize = 8;                // voxels per skipping brick edge
  int coarseBricks = 4;             // bricks per edge of the octree's upper level (0: off)
  int fineBrickSize = 2;            // ray packets: finer skipping blocks inside bricks (0: off;
                                    // powers of two only, else off)
  int tileSize = 16;                // pixels per tile edge
  bool packets = true;              // AVX2 / AVX-512: march in ray packets (every mode but int32
                                    // volumes and on-the-fly gradients; packet_march.hpp)
  GradientStorage gradientStorage = GradientStorage::Auto;
  // The most the renderer's own data may take (bytes; 0: defaultRendererBudget). Auto storage
  // steps down to what fits; a forced storage or the skipping grids over it are refused with an
  // InputError naming the bytes needed, before anything is allocated.
  std::uint64_t memoryCap = 0;
  // Volumes of at least this many voxels build their gradient grid in the background after the
  // second shaded frame (one-shot renders never build it); frames until it is ready use
  // on-the-fly gradients. Smaller ones (the shared CT, 17.5 M voxels, ~1 s) build it before their
  // first shaded frame.
  std::int64_t asyncGradientVoxels = std::int64_t(1) << 25;
};

class CpuRenderer final : public Renderer {
 public:
  // Throws ll::InputError when options.simd (or LAYERLENS_ISA) names an ISA this CPU or build lacks.
  explicit CpuRenderer(std::shared_ptr<const Volume> volume, const CpuRendererOptions& options = {});
  ~CpuRenderer() override;
  CpuRenderer(const CpuRenderer&) = delete;
  CpuRenderer& operator=(const CpuRenderer&) = delete;

  // Bakes the TF over the volume's value range and re-classifies the brick grid (the min-max
  // ranges stay; only the per-brick visibility flags are recomputed).
  void setTransferFunction(const TransferFunction& tf) override;
  const TransferFunction& transferFunction() const override { return baked_.source(); }
  const BakedTf& bakedTf() const { return baked_; }

  // Renders into `out` (resized to camera.width x camera.height). worldFromModel is the model
  // pose (identity: the volume where its header puts it).
  FrameStats render(const Camera& camera, const Mat4& worldFromModel, const RenderSettings& settings, Image& out,
                    const RenderControl& control = {}) override;
  using Renderer::render;

  // The first sample along the ray through full-resolution pixel (px, py) of `camera` whose
  // classification (the TF, lenses and label-aware sampling exactly as render() applies them,
  // without jitter) has a non-zero opacity: the point the user sees there, in the volume's own
  // (model) frame, i.e. before worldFromModel. nullopt when the ray shows nothing.
  std::optional<Vec3> firstVisiblePoint(const Camera& camera, const Mat4& worldFromModel,
                                        const RenderSettings& settings, double px, double py);

  const Volume& volume() const override { return *volume_; }
  const VolumeGeometry& geometry() const override { return geometry_; }
  ValueRange valueRange() const override { return range_; }
  SimdLevel simdLevel() const { return simd_; }
  // Switches the tile code between frames, clamped to the best level available (for tests and
  // benchmarks that loop over levels; users' requests go through the constructor, which refuses).
  void setSimdLevel(SimdLevel s);
  int threads() const override { return threads_; }
  std::string backendName() const override { return "cpu"; }
  std::string isaName() const override { return simdLevelName(simd_); }
  std::string description() const override;
  const CpuRendererOptions& options() const { return options_; }
  // Host memory this renderer holds, bytes: the volume (shared, counted here once), the gradient
  // grid once built, the brick grids, the coarse-frame buffer and the step-corrected TF tables
  // (the baked source table and a lens's own tables, kilobytes beside the rest, are not counted).
  std::size_t memoryBytes() const override;
  // The renderer's own part of memoryBytes(): everything but the (shared) volume.
  std::uint64_t ownMemoryBytes() const;
  // Share of bricks the current TF classifies as visible (for stats and tests).
  double visibleBrickShare() const override;
  // Time spent building the gradient grid (0 until a shaded frame needed it and it was built), ms.
  double gradientBuildMs() const override { return gradientMs_.load(std::memory_order_acquire); }
  // The storage the gradient grid uses (never Auto: resolved in the constructor).
  GradientStorage gradientStorage() const { return storage_; }
  // Is the gradient grid built (frames then use it instead of on-the-fly gradients)?
  bool gradientsReady() const { return gradientsReady_.load(std::memory_order_acquire); }
  // Blocks until the gradient grid a shaded frame asked for is built: joins the background
  // build, or builds it now when no second frame started one (returns at once when none is wanted).
  void waitForGradients() override;
  // Progress of the slow one-off work of big volumes (the gradient grid, stage "gradients", from
  // the worker threads); empty (the default): none.
  void setProgress(ProgressFn progress) override { progress_ = std::move(progress); }
  // The step-corrected tables of the last frame (the lens builds its classifier from these).
  const StepTables& stepTables(float opacityExponent);
  // The same with the pre-integrated table (baked on first use after a TF change: ~0.1-1 s).
  const StepTables& preintStepTables(float opacityExponent);

  // Lenses (issue 5, docs/lens.md): an empty set renders the plain path. Cheap to change per
  // frame (the per-lens tables are rebuilt only when a lens's band, mode or factors change).
  void setLenses(const LensSet& lenses) override { lensSet_ = lenses; }
  const LensSet& lenses() const override { return lensSet_; }
  // Label-aware sampling of layered volumes (labeled_sampler.hpp); count == 0 turns it off.
  void setLabelBands(const LabelBandsView& labels) override { labels_ = labels; }
  const LabelBandsView& labelBands() const override { return labels_; }

 private:
  bool prepareJob(const Camera& camera, const Mat4& worldFromModel, const RenderSettings& settings,
                  detail::TileJob& job);
  void buildBricks();
  bool fineGridEnabled() const;
  void classifyBricks();
  void markOneLabelBlocks();
  void markRecordLabels(detail::TileJob& job);
  SkipLevels skipLevels() const;
  // Gradient grid (the memory parts of the renderer; cpu_renderer_memory.cpp).
  void planMemory();
  void buildGradients(const std::atomic<bool>* cancel);
  // Sets the job's gradient fields for this frame; true when the grid should be built after it.
  bool fillGradients(detail::TileJob& job);
  void startGradientBuild();
  void stopGradientBuild();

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
  LabelBandsView oneLabelFor_;             // the bands fineFlags_' kFineOneLabel bits were made for
  bool oneLabelValid_ = false;
  // The bands whose labels the records' x bits hold (count 0: none yet; the records are built
  // once, so these stay true until the bands change).
  LabelBandsView recordLabelsFor_;
  int fbx_ = 0, fby_ = 0, fbz_ = 0;
  GradientStorage storage_ = GradientStorage::None;
  // Written by the build (maybe on buildThread_) before gradientsReady_ is set; read by frames after.
  std::vector<std::int16_t> gradients_;    // Records
  std::vector<std::int8_t> compact_;       // Compact
  float gradientScale_ = 1.f;
  bool gradientHasValue_ = false;  // records carry the value too (PackedSampler)
  float gradientValueOffset_ = 0.f;
  std::atomic<double> gradientMs_{0.0};
  std::atomic<bool> gradientsReady_{false};
  std::atomic<std::uint64_t> gradientBytes_{0};
  bool gradientsStarted_ = false;
  int shadedFramesWithoutGrid_ = 0;
  std::atomic<bool> cancelBuild_{false};
  std::thread buildThread_;
  ProgressFn progress_;
  std::vector<Rgba8> lowRes_;
  LensSet lensSet_;
  LensTables lensTables_;
  LabelBandsView labels_;
  struct Arena;
  std::unique_ptr<Arena> arena_;
};

}  // namespace ll::render
