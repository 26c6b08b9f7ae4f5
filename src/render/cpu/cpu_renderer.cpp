#include "render/cpu/cpu_renderer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "core/error.hpp"
#include "render/common/brick_grid.hpp"
#include "render/common/upscale.hpp"
#include "render/cpu/tile_job.hpp"

namespace ll::render {

struct CpuRenderer::Arena {
  explicit Arena(int n) : arena(n) {}
  tbb::task_arena arena;
};

namespace {

detail::TileFn tileFunction(SimdLevel s) {
  switch (s) {
#if defined(LAYERLENS_HAVE_AVX512_TILES)
    case SimdLevel::Avx512: return &detail::renderTilesAvx512;
#endif
#if defined(LAYERLENS_HAVE_AVX2_TILES)
    case SimdLevel::Avx2: return &detail::renderTilesAvx2;
#endif
    default: return &detail::renderTilesScalar;
  }
}

}  // namespace

CpuRenderer::CpuRenderer(std::shared_ptr<const Volume> volume, const CpuRendererOptions& options)
    : volume_(std::move(volume)), options_(options) {
  LL_CHECK(volume_ != nullptr);
  LL_CHECK(!volume_->empty());
  const Dims& d = volume_->dims();
  geometry_.worldFromVoxel = volume_->worldFromVoxel();
  geometry_.nx = int(d.x);
  geometry_.ny = int(d.y);
  geometry_.nz = int(d.z);
  range_ = volume_->valueRange();
  threads_ = options_.threads > 0 ? options_.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  arena_ = std::make_unique<Arena>(threads_);
  if (options_.brickSize < 2) options_.brickSize = 2;
  if (options_.tileSize < 4) options_.tileSize = 4;
  simd_ = resolveIsa(options_.simd);
  planMemory();  // refuses a budget too small before anything big is allocated
  buildBricks();
}

CpuRenderer::~CpuRenderer() { stopGradientBuild(); }

std::string CpuRenderer::description() const {
  return "cpu " + isaName() + ", " + std::to_string(threads_) + (threads_ == 1 ? " thread" : " threads");
}

void CpuRenderer::setSimdLevel(SimdLevel s) {
  SimdLevel best = detectSimdLevel();
  simd_ = (s == SimdLevel::Auto || int(s) > int(best)) ? best : s;
}

bool CpuRenderer::fineGridEnabled() const {
  auto pow2 = [](int v) { return v > 0 && (v & (v - 1)) == 0; };
  const int F = options_.fineBrickSize, B = options_.brickSize;
  return F > 0 && F < B && pow2(F) && pow2(B) && (options_.coarseBricks <= 1 || pow2(options_.coarseBricks));
}

void CpuRenderer::buildBricks() {
  BrickGrid g;
  arena_->arena.execute(
      [&] { g = buildBrickGrid(*volume_, options_.brickSize, fineGridEnabled() ? options_.fineBrickSize : 0); });
  brickRanges_ = std::move(g.bricks.ranges);
  bx_ = g.bricks.bx;
  by_ = g.bricks.by;
  bz_ = g.bricks.bz;
  fineRanges_ = std::move(g.fine.ranges);
  fbx_ = g.fine.bx;
  fby_ = g.fine.by;
  fbz_ = g.fine.bz;
}

void CpuRenderer::setTransferFunction(const TransferFunction& tf) {
  baked_ = BakedTf(resolveUnits(tf, *volume_), float(range_.min), float(range_.max));
  haveTf_ = true;
  stepCache_.clear();
  preintBaked_ = BakedTf();  // re-baked on the next pre-integrated frame
  preintSteps_ = StepTables();
  lensTables_.invalidate();
  classifyBricks();
}

void CpuRenderer::classifyBricks() {
  TfTableView v = baked_.view();
  std::vector<std::int32_t> prefix = opacityPrefix(v.entries, v.size);
  OpacityRangeView range{prefix.data(), v.size, v.lo, v.hi};
  // On the renderer's arena: the flag loops are parallel (brick_grid.hpp, skip_flags.hpp).
  arena_->arena.execute([&] { brickVisible_ = brickFlags(brickRanges_, range); });
  const SkipLevels levels = skipLevels();
  cbx_ = levels.cbx;
  cby_ = levels.cby;
  cbz_ = levels.cbz;
  coarseFlags_ = coarseSkipFlags(brickVisible_, levels);
  // The fine blocks' flags with their brick's and coarse block's and their empty cubes
  // (skip_grid.hpp), + 3 bytes of padding for the packets' 32-bit gathers.
  fineFlags_.clear();
  if (!fineRanges_.empty()) {
    arena_->arena.execute([&] {
      fineFlags_ = fineSkipFlags(fineRanges_, range, brickVisible_, coarseFlags_, levels, 3);
      markEmptyRadii(fineFlags_.data(), fbx_, fby_, fbz_);
    });
  }
  oneLabelValid_ = false;
}

// Sets the fine flags' kFineOneLabel bit for the current label bands (when they changed since
// the bits were made): the ray packets take the plain trilinear value where every lane's block
// has one label, skipping the label-aware rule's per-corner work.
void CpuRenderer::markOneLabelBlocks() {
  if (labels_.count == 0 || fineFlags_.empty()) return;
  if (oneLabelValid_ && oneLabelFor_.sameAs(labels_)) return;
  const VolumeView v = volume_->view();
  const bool exact = v.slope == 1.f && v.intercept == 0.f;
  const LabelBandsView bands = labels_;
  arena_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, fineRanges_.size(), 1 << 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i < r.end(); ++i) {
                          const bool one = oneLabelOver(bands, fineRanges_[i].lo, fineRanges_[i].hi, exact);
                          fineFlags_[i] =
                              std::uint8_t((fineFlags_[i] & ~kFineOneLabel) | (one ? kFineOneLabel : 0));
                        }
                      });
  });
  oneLabelFor_ = labels_;
  oneLabelValid_ = true;
  lensTables_.invalidateWords();
}

// Label-aware frames from the records: writes each voxel's label under the current bands into
// the low bits of its record's x (GradientGridView::labelBits), once per set of bands, so the
// ray packets read the corners' labels with their records. Only where the records hold the
// value (the label is then that of the exact stored value, as the bands give it).
void CpuRenderer::markRecordLabels(detail::TileJob& job) {
  if (labels_.count == 0 || job.gradients.data == nullptr || !job.gradients.hasValue) return;
  if (labels_.count > GradientGridView::kRecordLabelMask) return;
  if (!recordLabelsFor_.sameAs(labels_)) {  // (labels_.count > 0 here: never the initial set)
    const LabelBandsView bands = labels_;
    const VolumeView v = volume_->view();
    const float offset = gradientValueOffset_;
    std::int16_t* g = gradients_.data();
    const std::size_t count = gradients_.size() / 4;
    constexpr int kMask = GradientGridView::kRecordLabelMask;
    arena_->arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1 << 16), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
          std::int16_t* o = g + i * 4;
          // (The value as the packets and LabeledSampler compute it from the stored one.)
          const float value = (float(o[3]) + offset) * v.slope + v.intercept;
          o[0] = std::int16_t((o[0] & ~kMask) | bands.labelOf(value));
        }
      });
    });
    recordLabelsFor_ = bands;
  }
  job.gradients.labelBits = true;
}

std::size_t CpuRenderer::memoryBytes() const { return std::size_t(volume_->byteSize() + ownMemoryBytes()); }

SkipLevels CpuRenderer::skipLevels() const {
  SkipLevels s;
  s.bx = bx_;
  s.by = by_;
  s.bz = bz_;
  const int C = options_.coarseBricks;
  s.coarseBricks = C;
  if (C > 1) {
    s.cbx = (bx_ + C - 1) / C;
    s.cby = (by_ + C - 1) / C;
    s.cbz = (bz_ + C - 1) / C;
  }
  if (!fineRanges_.empty()) {
    s.fbx = fbx_;
    s.fby = fby_;
    s.fbz = fbz_;
    s.finePerBrick = options_.brickSize / options_.fineBrickSize;
  }
  return s;
}

double CpuRenderer::visibleBrickShare() const {
  if (brickVisible_.empty()) return 0.0;
  std::size_t n = 0;
  for (auto v : brickVisible_) n += v;
  return double(n) / double(brickVisible_.size());
}

const StepTables& CpuRenderer::stepTables(float exponent) {
  for (const auto& s : stepCache_)
    if (s.exponent() == exponent) return s;
  if (stepCache_.size() >= 4) stepCache_.erase(stepCache_.begin());
  stepCache_.emplace_back(baked_.view(), exponent);
  return stepCache_.back();
}

const StepTables& CpuRenderer::preintStepTables(float exponent) {
  if (preintBaked_.preintSize() == 0) {
    BakeOptions o;
    o.size = baked_.size();
    o.perBand = false;
    o.preintegrated = true;
    preintBaked_ = BakedTf(baked_.source(), float(range_.min), float(range_.max), o);
    preintSteps_ = StepTables();
  }
  if (preintSteps_.exponent() != exponent || !preintSteps_.view().hasPreintegrated())
    preintSteps_ = StepTables(preintBaked_.view(), exponent);
  return preintSteps_;
}

// Everything a frame's rays need (the tiles and firstVisiblePoint alike) except the output.
// True when the gradient grid should be built once the frame is done (fillGradients).
bool CpuRenderer::prepareJob(const Camera& camera, const Mat4& worldFromModel, const RenderSettings& settings,
                             detail::TileJob& job) {
  LL_CHECK(haveTf_);
  LL_CHECK(camera.width > 0 && camera.height > 0);
  job.frame = makeFrameParams(camera, worldFromModel, geometry_, settings, float(range_.max - range_.min),
                              baked_.source().opacityUnitVoxels);
  // Pre-integration applies to the plain TF only (the lens and label-aware sampling stay
  // post-classified: RenderSettings::preintegrated).
  const bool preint = settings.preintegrated && lensSet_.empty() && labels_.count == 0;
  const StepTables& st = preint ? preintStepTables(job.frame.opacityExponent) : stepTables(job.frame.opacityExponent);
  job.volume = volume_->view();
  {
    Mat4 inv;
    if (!invert(geometry_.worldFromVoxel, inv)) inv = Mat4::identity();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) job.modelGradFromVoxelGrad.m[i][j] = float(inv.m[j][i]);
  }
  const bool buildGridAfterFrame = fillGradients(job);
  markOneLabelBlocks();
  markRecordLabels(job);
  job.grid = SkipGridView{brickRanges_.data(), brickVisible_.data(), bx_, by_, bz_, options_.brickSize,
                          1.f / float(options_.brickSize)};
  if (!coarseFlags_.empty()) {
    job.grid.coarseFlags = coarseFlags_.data();
    job.grid.cbx = cbx_;
    job.grid.cby = cby_;
    job.grid.cbz = cbz_;
    job.grid.coarseSize = options_.brickSize * options_.coarseBricks;
    job.grid.invCoarseSize = 1.f / float(job.grid.coarseSize);
  }
  if (!fineFlags_.empty()) {
    job.grid.fineFlags = fineFlags_.data();
    job.grid.fbx = fbx_;
    job.grid.fby = fby_;
    job.grid.fbz = fbz_;
    job.grid.fineSize = options_.fineBrickSize;
    job.grid.invFineSize = 1.f / float(options_.fineBrickSize);
  }
  job.classifier = TfClassifier{st.view(), st.range(), brickVisible_.data(), preint, job.frame.stepMm};
  job.tfHalf = st.halfEntries();
  job.preintHalf = st.halfPreint();
  const bool packets = options_.packets && simd_ != SimdLevel::Scalar;
  if (!lensSet_.empty()) {
    lensTables_.prepare(lensSet_, baked_, job.frame.opacityExponent, st, brickVisible_, brickRanges_);
    job.lens = lensTables_.classifier(lensSet_, st, brickVisible_, camera);
    job.useLens = true;
    if (packets) {
      arena_->arena.execute([&] { lensTables_.preparePackets(lensSet_, st, fineFlags_, fineRanges_, skipLevels()); });
      job.lensHalf = lensTables_.halfTables();
      job.lensFineWords = lensTables_.fineWords();
    }
  }
  job.labels = labels_;
  job.labelAware = labels_.count > 0;
  return buildGridAfterFrame;
}

FrameStats CpuRenderer::render(const Camera& camera, const Mat4& worldFromModel, const RenderSettings& settings,
                               Image& out, const RenderControl& control) {
  auto t0 = std::chrono::steady_clock::now();
  detail::TileJob job;
  const bool buildGridAfterFrame = prepareJob(camera, worldFromModel, settings, job);
  const int rw = job.frame.renderWidth, rh = job.frame.renderHeight;
  const bool direct = rw == camera.width && rh == camera.height;
  if (out.width() != camera.width || out.height() != camera.height) out = Image(camera.width, camera.height);
  if (direct) {
    job.out = out.data();
  } else {
    lowRes_.resize(std::size_t(rw) * std::size_t(rh));
    job.out = lowRes_.data();
  }
  job.packets = options_.packets;
  job.tileW = job.tileH = options_.tileSize;
  job.tilesX = (rw + job.tileW - 1) / job.tileW;
  job.tilesY = (rh + job.tileH - 1) / job.tileH;
  const int nTiles = job.tilesX * job.tilesY;
  detail::TileFn fn = tileFunction(simd_);
  std::atomic<std::uint64_t> rays{0}, samples{0}, skipped{0}, shaded{0}, packetRays{0};
  std::atomic<bool> cancelled{false};
  arena_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, nTiles, 1), [&](const tbb::blocked_range<int>& r) {
      if (control.cancel && control.cancel->load(std::memory_order_relaxed)) {
        cancelled.store(true, std::memory_order_relaxed);
        return;
      }
      detail::TileStats ts;
      fn(job, r.begin(), r.end(), ts);
      rays += ts.rays;
      samples += ts.samples;
      skipped += ts.skipped;
      shaded += ts.shaded;
      packetRays += ts.packetRays;
    });
  });
  if (!direct) upscaleBilinear(lowRes_.data(), rw, rh, out);
  if (buildGridAfterFrame) startGradientBuild();
  FrameStats s;
  s.rays = rays.load();
  s.samples = samples.load();
  s.skipped = skipped.load();
  s.shaded = shaded.load();
  s.packetRays = packetRays.load();
  s.width = rw;
  s.height = rh;
  s.cancelled = cancelled.load();
  s.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace ll::render
