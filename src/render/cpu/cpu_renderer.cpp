#include "render/cpu/cpu_renderer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "core/error.hpp"
#include "render/cpu/footprint.hpp"
#include "render/cpu/tile_job.hpp"
#include "render/kernel/volume_prep.hpp"

namespace ll::render {

struct CpuRenderer::Arena {
  explicit Arena(int n) : arena(n) {}
  tbb::task_arena arena;
};

const char* simdLevelName(SimdLevel s) {
  switch (s) {
    case SimdLevel::Auto: return "auto";
    case SimdLevel::Scalar: return "scalar";
    case SimdLevel::Avx2: return "avx2";
    case SimdLevel::Avx512: return "avx512";
  }
  return "?";
}

SimdLevel detectSimdLevel() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
#if defined(LAYERLENS_HAVE_AVX512_TILES)
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
      __builtin_cpu_supports("bmi2"))
    return SimdLevel::Avx512;
#endif
#if defined(LAYERLENS_HAVE_AVX2_TILES)
  // (the AVX2 unit is built with -mfma -mbmi2 -mf16c: the ray packets' binary16 table)
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2") &&
      __builtin_cpu_supports("f16c"))
    return SimdLevel::Avx2;
#endif
#endif
  return SimdLevel::Scalar;
}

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

template <class F>
void forRange(tbb::task_arena& arena, int n, F&& f) {
  arena.execute([&] { tbb::parallel_for(tbb::blocked_range<int>(0, n), [&](const tbb::blocked_range<int>& r) { for (int i = r.begin(); i < r.end(); ++i) f(i); }); });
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
  const auto path = volume_->meta().find("path");
  checkMemoryCap(cpuRendererFootprint(*volume_, options_), options_.memoryCap, "rendering",
                 path == volume_->meta().end() ? std::string() : path->second);
  setSimdLevel(options_.simd);
  buildBricks();
}

CpuRenderer::~CpuRenderer() = default;

void CpuRenderer::setSimdLevel(SimdLevel s) {
  SimdLevel best = detectSimdLevel();
  simd_ = (s == SimdLevel::Auto || int(s) > int(best)) ? best : s;
}

namespace {
// Min-max ranges of the B-voxel bricks of a volume (brickValueRange per brick); n* are the brick counts.
void buildRanges(tbb::task_arena& arena, const Volume& v, const VolumeGeometry& g, int B, int border, int& bx, int& by,
                 int& bz, std::vector<BrickRange>& out) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  bx = (std::max(nx - 1, 1) + B - 1) / B;
  by = (std::max(ny - 1, 1) + B - 1) / B;
  bz = (std::max(nz - 1, 1) + B - 1) / B;
  out.assign(std::size_t(bx) * by * bz, BrickRange{0.f, 0.f});
  const double slope = v.slope(), icpt = v.intercept();
  dispatchVoxelType(v.type(), [&](auto tag) {
    using T = decltype(tag);
    const T* data = static_cast<const T*>(v.data());
    forRange(arena, bz, [&](int kz) {
      for (int ky = 0; ky < by; ++ky)
        for (int kx = 0; kx < bx; ++kx)
          out[(std::size_t(kz) * by + ky) * bx + kx] = brickValueRange(data, nx, ny, nz, B, kx, ky, kz, slope, icpt, border);
    });
  });
}
}  // namespace

// The fine blocks' ranges cover exactly the voxels their points interpolate from, [kF, (k+1)F]:
// a sample the packets jump over lies in the block, or, by a rounding error past an exit face,
// interpolates the voxel beyond it with a weight of that error.
constexpr int kFineBorder = 0;

void CpuRenderer::buildBricks() {
  buildRanges(arena_->arena, *volume_, geometry_, options_.brickSize, 1, bx_, by_, bz_, brickRanges_);
  auto pow2 = [](int v) { return v > 0 && (v & (v - 1)) == 0; };
  const int F = options_.fineBrickSize, B = options_.brickSize;
  if (F > 0 && F < B && pow2(F) && pow2(B) && (options_.coarseBricks <= 1 || pow2(options_.coarseBricks)))
    buildRanges(arena_->arena, *volume_, geometry_, options_.fineBrickSize, kFineBorder, fbx_, fby_, fbz_, fineRanges_);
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
  brickVisible_.resize(brickRanges_.size());
  for (std::size_t i = 0; i < brickRanges_.size(); ++i)
    brickVisible_[i] = range.any(brickRanges_[i].lo, brickRanges_[i].hi) ? 1 : 0;
  const int C = options_.coarseBricks;
  coarseFlags_.clear();
  if (C > 1 && !brickVisible_.empty()) {
    cbx_ = (bx_ + C - 1) / C;
    cby_ = (by_ + C - 1) / C;
    cbz_ = (bz_ + C - 1) / C;
    coarseFlags_.assign(std::size_t(cbx_) * cby_ * cbz_, 0);
    for (int cz = 0; cz < cbz_; ++cz)
      for (int cy = 0; cy < cby_; ++cy)
        for (int cx = 0; cx < cbx_; ++cx) {
          bool any = false, all = true;
          for (int z = cz * C; z < std::min((cz + 1) * C, bz_); ++z)
            for (int y = cy * C; y < std::min((cy + 1) * C, by_); ++y)
              for (int x = cx * C; x < std::min((cx + 1) * C, bx_); ++x) {
                const bool v = brickVisible_[(std::size_t(z) * by_ + y) * bx_ + x] != 0;
                any = any || v;
                all = all && v;
              }
          coarseFlags_[(std::size_t(cz) * cby_ + cy) * cbx_ + cx] = std::uint8_t((any ? 1 : 0) | (all ? 2 : 0));
        }
  }
  // The fine blocks' flags with their brick's and coarse block's (skip_grid.hpp).
  fineFlags_.assign(fineRanges_.empty() ? 0 : fineRanges_.size() + 3, 0);
  if (!fineRanges_.empty()) {
    const int per = options_.brickSize / options_.fineBrickSize;  // fine blocks per brick edge
    for (int z = 0; z < fbz_; ++z)
      for (int y = 0; y < fby_; ++y)
        for (int x = 0; x < fbx_; ++x) {
          const std::size_t i = (std::size_t(z) * fby_ + y) * fbx_ + x;
          const int bx = x / per, by = y / per, bz = z / per;
          const bool brick = brickVisible_[(std::size_t(bz) * by_ + by) * bx_ + bx] != 0;
          const bool coarse = coarseFlags_.empty() || (coarseFlags_[(std::size_t(bz / C) * cby_ + by / C) * cbx_ + bx / C] & 1) != 0;
          const bool own = range.any(fineRanges_[i].lo, fineRanges_[i].hi);
          fineFlags_[i] = std::uint8_t((own ? 1 : 0) | (brick ? 2 : 0) | (coarse ? 4 : 0));
        }
  }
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

void CpuRenderer::buildGradients() {
  auto t0 = std::chrono::steady_clock::now();
  const int nx = geometry_.nx, ny = geometry_.ny, nz = geometry_.nz;
  Mat4 inv;
  if (!invert(geometry_.worldFromVoxel, inv)) inv = Mat4::identity();
  double G[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) G[i][j] = inv.m[j][i];
  const double slope = volume_->slope();
  // The record's 4th int16 holds the stored value where that is exact (PackedSampler).
  const VoxelType type = volume_->type();
  gradientHasValue_ = type == VoxelType::UInt8 || type == VoxelType::Int16 || type == VoxelType::UInt16;
  gradientValueOffset_ = type == VoxelType::UInt16 ? 32768.f : 0.f;
  const int valueOffset = int(gradientValueOffset_);
  std::vector<double> maxPerSlice(std::size_t(nz), 0.0);
  gradients_.assign(std::size_t(volume_->voxelCount()) * 4, 0);
  // Progress per slice of the two passes, for volumes big enough to take seconds (256^3 and up;
  // a 256x256x108 CT takes under a second on two threads): smaller ones would only flash a bar
  // or fill a log with lines.
  const bool reportProgress = progress_ && volume_->voxelCount() >= (std::int64_t(1) << 24);
  std::atomic<int> slicesDone{0};
  auto sliceDone = [&] {
    if (reportProgress) progress_("gradients", double(slicesDone.fetch_add(1) + 1) / double(2 * nz));
  };
  if (reportProgress) progress_("gradients", 0.0);
  dispatchVoxelType(volume_->type(), [&](auto tag) {
    using T = decltype(tag);
    const T* data = static_cast<const T*>(volume_->data());
    auto grad = [&](int x, int y, int z, double out[3]) { voxelGradient(data, nx, ny, nz, x, y, z, G, slope, out); };
    // Pass 1: the largest component, for the int16 scale. Pass 2: quantize.
    forRange(arena_->arena, nz, [&](int z) {
      double m = 0.0, g[3];
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          grad(x, y, z, g);
          m = std::max({m, std::fabs(g[0]), std::fabs(g[1]), std::fabs(g[2])});
        }
      maxPerSlice[std::size_t(z)] = m;
      sliceDone();
    });
    double m = *std::max_element(maxPerSlice.begin(), maxPerSlice.end());
    if (!(m > 0.0)) m = 1.0;
    gradientScale_ = float(m / 32767.0);
    const double q = 32767.0 / m;
    forRange(arena_->arena, nz, [&](int z) {
      double g[3];
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          grad(x, y, z, g);
          std::int16_t* o = gradients_.data() + ((std::int64_t(z) * ny + y) * std::int64_t(nx) + x) * 4;
          for (int i = 0; i < 3; ++i) o[i] = std::int16_t(std::lround(g[i] * q));
          if (gradientHasValue_)
            o[3] = std::int16_t(int(data[(std::int64_t(z) * ny + y) * std::int64_t(nx) + x]) - valueOffset);
        }
      sliceDone();
    });
  });
  gradientMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

FrameStats CpuRenderer::render(const Camera& camera, const Mat4& worldFromModel, const RenderSettings& settings,
                               Image& out, const RenderControl& control) {
  auto t0 = std::chrono::steady_clock::now();
  LL_CHECK(haveTf_);
  LL_CHECK(camera.width > 0 && camera.height > 0);
  detail::TileJob job;
  job.frame = makeFrameParams(camera, worldFromModel, geometry_, settings, float(range_.max - range_.min),
                              baked_.source().opacityUnitVoxels);
  // Pre-integration applies to the plain TF only (the lens and label-aware sampling stay
  // post-classified: RenderSettings::preintegrated).
  const bool preint = settings.preintegrated && lensSet_.empty() && labels_.count == 0;
  const StepTables& st = preint ? preintStepTables(job.frame.opacityExponent) : stepTables(job.frame.opacityExponent);
  if (job.frame.shading && options_.gradients == GradientMode::Precomputed && gradients_.empty()) buildGradients();
  job.volume = volume_->view();
  {
    Mat4 inv;
    if (!invert(geometry_.worldFromVoxel, inv)) inv = Mat4::identity();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) job.modelGradFromVoxelGrad.m[i][j] = float(inv.m[j][i]);
  }
  job.gradientMode = options_.gradients;
  job.gradients = GradientGridView{gradients_.empty() ? nullptr : gradients_.data(), gradientScale_, gradientHasValue_,
                                   gradientValueOffset_};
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
  if (!lensSet_.empty()) {
    lensTables_.prepare(lensSet_, baked_, job.frame.opacityExponent, st, brickVisible_, brickRanges_);
    job.lens = lensTables_.classifier(lensSet_, st, brickVisible_, camera);
    job.useLens = true;
  }
  job.labels = labels_;
  job.labelAware = labels_.count > 0;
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
  std::atomic<std::uint64_t> rays{0}, samples{0}, skipped{0}, shaded{0};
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
    });
  });
  if (!direct) upscaleBilinear(lowRes_.data(), rw, rh, out);
  FrameStats s;
  s.rays = rays.load();
  s.samples = samples.load();
  s.skipped = skipped.load();
  s.shaded = shaded.load();
  s.width = rw;
  s.height = rh;
  s.cancelled = cancelled.load();
  s.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

void upscaleBilinear(const Rgba8* src, int w, int h, Image& out) {
  const int W = out.width(), H = out.height();
  const float sx = float(w) / float(W), sy = float(h) / float(H);
  for (int y = 0; y < H; ++y) {
    float fy = std::clamp((float(y) + 0.5f) * sy - 0.5f, 0.f, float(h - 1));
    int y0 = int(fy), y1 = std::min(y0 + 1, h - 1);
    float ty = fy - float(y0);
    for (int x = 0; x < W; ++x) {
      float fx = std::clamp((float(x) + 0.5f) * sx - 0.5f, 0.f, float(w - 1));
      int x0 = int(fx), x1 = std::min(x0 + 1, w - 1);
      float tx = fx - float(x0);
      const Rgba8& a = src[std::size_t(y0) * w + x0];
      const Rgba8& b = src[std::size_t(y0) * w + x1];
      const Rgba8& c = src[std::size_t(y1) * w + x0];
      const Rgba8& d = src[std::size_t(y1) * w + x1];
      auto mix = [&](std::uint8_t p, std::uint8_t q, std::uint8_t r, std::uint8_t s) {
        float top = float(p) + (float(q) - float(p)) * tx, bot = float(r) + (float(s) - float(r)) * tx;
        return std::uint8_t(top + (bot - top) * ty + 0.5f);
      };
      out.at(x, y) = Rgba8{mix(a.r, b.r, c.r, d.r), mix(a.g, b.g, c.g, d.g), mix(a.b, b.b, c.b, d.b), mix(a.a, b.a, c.a, d.a)};
    }
  }
}

}  // namespace ll::render
