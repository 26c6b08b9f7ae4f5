// The memory parts of CpuRenderer: the budget, the gradient grid's storage (8-byte records,
// 4-byte compact gradients, or none), its build (before the first shaded frame for small
// volumes, in the background after it for big ones) and what the renderer holds
// (docs/render.md, "Memory and big volumes").
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <new>

#include "core/error.hpp"
#include "core/huge_pages.hpp"
#include "core/memory_budget.hpp"
#include "render/common/brick_grid.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "render/cpu/tile_job.hpp"
#include "render/kernel/volume_prep.hpp"

namespace ll::render {

namespace {

constexpr std::uint64_t kMiB = std::uint64_t(1) << 20;

// Progress of the build per z slice, for volumes big enough to take seconds (256^3 and up; a
// 256x256x108 CT takes under a second on two threads): smaller ones would only flash a bar.
struct SliceProgress {
  const ProgressFn& fn;
  bool on;
  int total;
  std::atomic<int> done{0};
  SliceProgress(const ProgressFn& f, std::int64_t voxels, int slices)
      : fn(f), on(bool(f) && voxels >= (std::int64_t(1) << 24)), total(slices) {
    if (on) fn("gradients", 0.0);
  }
  void slice() {
    if (on) fn("gradients", double(done.fetch_add(1) + 1) / double(total));
  }
};

// f(z) for every z slice on the arena; false when cancelled (then some slices were skipped).
template <class F>
bool forSlices(tbb::task_arena& arena, int nz, const std::atomic<bool>* cancel, F&& f) {
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, nz), [&](const tbb::blocked_range<int>& r) {
      for (int z = r.begin(); z < r.end(); ++z) {
        if (cancel && cancel->load(std::memory_order_relaxed)) return;
        f(z);
      }
    });
  });
  return !(cancel && cancel->load(std::memory_order_relaxed));
}

// g as 3 int8 mantissas and an exponent byte: g ~ q * 2^(e - 128), |q| <= 127 (sampler.hpp).
void encodeCompactGradient(const double g[3], std::int8_t out[4]) {
  const double m = std::max({std::fabs(g[0]), std::fabs(g[1]), std::fabs(g[2])});
  out[0] = out[1] = out[2] = out[3] = 0;
  if (!(m > 0.0) || !std::isfinite(m)) return;  // the zero vector (e = 0)
  // The smallest power of two with m / 2^p <= 127, kept to the exponents the byte holds.
  int p;
  std::frexp(m / 127.0, &p);     // m / 127 = f * 2^p, f in [0.5, 1)
  p = std::clamp(p, -126, 127);  // (e = 1 would decode as a zero float exponent)
  const double k = std::ldexp(1.0, -p);
  for (int i = 0; i < 3; ++i) out[i] = std::int8_t(std::clamp<long>(std::lround(g[i] * k), -127, 127));
  out[3] = std::int8_t(std::uint8_t(p + 128));
}

}  // namespace

const char* gradientStorageName(GradientStorage s) {
  switch (s) {
    case GradientStorage::Auto:
      return "auto";
    case GradientStorage::Records:
      return "records";
    case GradientStorage::Compact:
      return "compact";
    case GradientStorage::None:
      return "none";
  }
  return "?";
}

std::uint64_t defaultRendererBudget(std::uint64_t volumeBytes) {
  return std::max(volumeBytes + 128 * kMiB, 768 * kMiB);
}

std::uint64_t gradientGridBytes(GradientStorage storage, std::int64_t voxels) {
  switch (storage) {
    case GradientStorage::Records:
      return std::uint64_t(voxels) * 4 * sizeof(std::int16_t);
    case GradientStorage::Compact:
      return std::uint64_t(voxels) * 4 * sizeof(std::int8_t);
    default:
      return 0;
  }
}

void CpuRenderer::planMemory() {
  // The skipping grids buildBricks() makes, counted before it allocates them.
  auto blocks = [&](int B) {
    return std::uint64_t(blockCount(geometry_.nx, B)) * std::uint64_t(blockCount(geometry_.ny, B)) *
           std::uint64_t(blockCount(geometry_.nz, B));
  };
  std::uint64_t grids = blocks(options_.brickSize) * (sizeof(BrickRange) + 1);
  if (options_.coarseBricks > 1) grids += blocks(options_.brickSize * options_.coarseBricks);
  if (fineGridEnabled()) grids += blocks(options_.fineBrickSize) * (sizeof(BrickRange) + 1);
  const std::uint64_t fixed = grids + kRendererTableAllowance;
  const std::uint64_t volumeBytes = volume_->byteSize();
  // A cap (--mem-cap-gib) covers the volume and the renderer's own data together; without one
  // the renderer's data has defaultRendererBudget.
  const bool capped = options_.memoryCap > 0;
  const std::uint64_t budget = !capped ? defaultRendererBudget(volumeBytes)
                               : options_.memoryCap > volumeBytes ? options_.memoryCap - volumeBytes
                                                                  : 0;
  auto refuse = [&](std::uint64_t gradientBytes) {
    MemoryEstimate e{{{"volume", volumeBytes},
                      {"gradients", gradientBytes},
                      {"skipping grids", grids},
                      {"tables", kRendererTableAllowance}}};
    checkMemoryCap(e, options_.memoryCap, "rendering",
                   volume_->meta().count("path") ? volume_->meta().at("path") : std::string());
  };
  if (capped && fixed > budget) refuse(0);
  if (options_.gradients != GradientMode::Precomputed) {
    storage_ = GradientStorage::None;
    return;
  }
  const std::int64_t n = volume_->voxelCount();
  if (options_.gradientStorage != GradientStorage::Auto) {
    storage_ = options_.gradientStorage;
    const std::uint64_t need = fixed + gradientGridBytes(storage_, n);
    if (capped && need > budget) refuse(gradientGridBytes(storage_, n));
    return;
  }
  storage_ = GradientStorage::None;
  for (GradientStorage s : {GradientStorage::Records, GradientStorage::Compact})
    if (fixed + gradientGridBytes(s, n) <= budget) {
      storage_ = s;
      break;
    }
}

void CpuRenderer::buildGradients(const std::atomic<bool>* cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  const int nx = geometry_.nx, ny = geometry_.ny, nz = geometry_.nz;
  Mat4 inv;
  if (!invert(geometry_.worldFromVoxel, inv)) inv = Mat4::identity();
  double G[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) G[i][j] = inv.m[j][i];
  const double slope = volume_->slope();
  const std::int64_t count = volume_->voxelCount();
  // Its own arena: a background build must not hold the frames' arena while a frame runs.
  tbb::task_arena arena(threads_);
  bool done = false;
  dispatchVoxelType(volume_->type(), [&](auto tag) {
    using T = decltype(tag);
    const T* data = static_cast<const T*>(volume_->data());
    auto grad = [&](int x, int y, int z, double out[3]) {
      voxelGradient(data, nx, ny, nz, x, y, z, G, slope, out);
    };
    auto at = [&](int y, int z) { return (std::int64_t(z) * ny + y) * std::int64_t(nx); };
    if (storage_ == GradientStorage::Records) {
      // The record's 4th int16 holds the stored value where that is exact (PackedSampler).
      const VoxelType type = volume_->type();
      gradientHasValue_ = type == VoxelType::UInt8 || type == VoxelType::Int16 || type == VoxelType::UInt16;
      gradientValueOffset_ = type == VoxelType::UInt16 ? 32768.f : 0.f;
      const int valueOffset = int(gradientValueOffset_);
      std::vector<double> maxPerSlice(std::size_t(nz), 0.0);
      gradients_.reserve(std::size_t(count) * 4);
      adviseHugePages(gradients_.data(), std::size_t(count) * 4 * sizeof(std::int16_t));
      gradients_.assign(std::size_t(count) * 4, 0);
      gradientBytes_.store(gradients_.capacity() * sizeof(std::int16_t));
      SliceProgress progress(progress_, count, 2 * nz);
      // Pass 1: the largest component, for the int16 scale. Pass 2: quantize.
      if (!forSlices(arena, nz, cancel, [&](int z) {
            double m = 0.0, g[3];
            for (int y = 0; y < ny; ++y)
              for (int x = 0; x < nx; ++x) {
                grad(x, y, z, g);
                m = std::max({m, std::fabs(g[0]), std::fabs(g[1]), std::fabs(g[2])});
              }
            maxPerSlice[std::size_t(z)] = m;
            progress.slice();
          }))
        return;
      double m = *std::max_element(maxPerSlice.begin(), maxPerSlice.end());
      if (!(m > 0.0)) m = 1.0;
      gradientScale_ = float(m / 32767.0);
      const double q = 32767.0 / m;
      done = forSlices(arena, nz, cancel, [&](int z) {
        double g[3];
        for (int y = 0; y < ny; ++y)
          for (int x = 0; x < nx; ++x) {
            grad(x, y, z, g);
            std::int16_t* o = gradients_.data() + (at(y, z) + x) * 4;
            for (int i = 0; i < 3; ++i) o[i] = std::int16_t(std::lround(g[i] * q));
            if (gradientHasValue_) o[3] = std::int16_t(int(data[at(y, z) + x]) - valueOffset);
          }
        progress.slice();
      });
    } else if (storage_ == GradientStorage::Compact) {
      // One pass: each record has its own exponent (sampler.hpp CompactGradientView).
      compact_.reserve(std::size_t(count) * 4);
      adviseHugePages(compact_.data(), std::size_t(count) * 4);
      compact_.assign(std::size_t(count) * 4, 0);
      gradientBytes_.store(compact_.capacity());
      SliceProgress progress(progress_, count, nz);
      done = forSlices(arena, nz, cancel, [&](int z) {
        double g[3];
        for (int y = 0; y < ny; ++y)
          for (int x = 0; x < nx; ++x) {
            grad(x, y, z, g);
            std::int8_t* o = compact_.data() + (at(y, z) + x) * 4;
            encodeCompactGradient(g, o);
          }
        progress.slice();
      });
    }
  });
  if (!done) return;
  gradientMs_.store(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  gradientsReady_.store(true, std::memory_order_release);
}

bool CpuRenderer::fillGradients(detail::TileJob& job) {
  const bool precomputed =
      options_.gradients == GradientMode::Precomputed && storage_ != GradientStorage::None;
  bool buildAfterFrame = false;
  if (precomputed && job.frame.shading && !gradientsStarted_) {
    if (volume_->voxelCount() < options_.asyncGradientVoxels) {
      gradientsStarted_ = true;
      buildGradients(nullptr);
    } else {
      // This frame on the fly. A second shaded frame says that more will follow (a viewer, a
      // turntable, a benchmark: not a one-shot `render`), so the grid is built after it.
      buildAfterFrame = ++shadedFramesWithoutGrid_ >= 2;
    }
  }
  const bool ready = precomputed && gradientsReady();
  job.gradientMode = ready ? GradientMode::Precomputed : GradientMode::OnTheFly;
  job.gradients = GradientGridView{};
  job.compactGradients = CompactGradientView{};
  if (ready && storage_ == GradientStorage::Records)
    job.gradients =
        GradientGridView{gradients_.data(), gradientScale_, gradientHasValue_, gradientValueOffset_};
  if (ready && storage_ == GradientStorage::Compact)
    job.compactGradients = CompactGradientView{compact_.data()};
  return buildAfterFrame;
}

void CpuRenderer::startGradientBuild() {
  gradientsStarted_ = true;
  cancelBuild_.store(false);
  buildThread_ = std::thread([this] {
    try {
      buildGradients(&cancelBuild_);
    } catch (const std::bad_alloc&) {
      // The grid did not fit after all (memory taken by others since the plan): frames stay on
      // the fly, which is correct, only slower.
      gradients_ = {};
      compact_ = {};
      gradientBytes_.store(0);
    }
  });
}

void CpuRenderer::stopGradientBuild() {
  cancelBuild_.store(true);
  if (buildThread_.joinable()) buildThread_.join();
}

void CpuRenderer::waitForGradients() {
  if (!gradientsStarted_ && shadedFramesWithoutGrid_ > 0) {
    gradientsStarted_ = true;
    buildGradients(nullptr);
  }
  if (buildThread_.joinable()) buildThread_.join();
}

std::uint64_t CpuRenderer::ownMemoryBytes() const {
  auto bytes = [](const auto& v) {
    return std::uint64_t(v.capacity()) * sizeof(typename std::decay_t<decltype(v)>::value_type);
  };
  std::uint64_t n = gradientBytes_.load() + bytes(brickRanges_) + bytes(brickVisible_) + bytes(coarseFlags_) +
                    bytes(fineRanges_) + bytes(fineFlags_) + bytes(lowRes_) + preintSteps_.bytes();
  for (const auto& s : stepCache_) n += s.bytes();
  return n;
}

}  // namespace ll::render
