#pragma once
// What one frame's tiles need: plain views into the renderer's state (no ownership).
// The per-ISA tile functions (tiles_scalar.cpp, tiles_avx2.cpp, tiles_avx512.cpp) all compile
// the same body (tiles_impl.hpp) around the one kernel (render/kernel/march.hpp).
#include <cstdint>

#include "core/image.hpp"
#include "core/volume_view.hpp"
#include "render/kernel/classifier.hpp"
#include "render/kernel/labeled_sampler.hpp"
#include "render/kernel/lens_classifier.hpp"
#include "render/kernel/frame.hpp"
#include "render/kernel/sampler.hpp"
#include "render/kernel/skip_grid.hpp"

namespace ll::render::detail {

struct TileJob {
  FrameParams frame;
  VolumeView volume;
  Mat3f modelGradFromVoxelGrad;
  GradientMode gradientMode = GradientMode::Precomputed;
  GradientGridView gradients;  // used when gradientMode == Precomputed and shading is on
  CompactGradientView compactGradients;  // instead of `gradients` when set (big volumes: cpu_renderer.hpp)
  SkipGridView grid;
  TfClassifier classifier;
  // Lens (issue 5): used instead of `classifier` when useLens; label-aware sampling when labelAware.
  LensClassifier lens;
  bool useLens = false;
  LabelBandsView labels;
  bool labelAware = false;
  // The ray packets' binary16 tables and lens skip words (packet_march.hpp):
  const std::uint16_t* tfHalf = nullptr;      // classifier.table (StepTables::halfEntries)
  const std::uint16_t* preintHalf = nullptr;  // classifier.table.preint (StepTables::halfPreint)
  const std::uint16_t* lensHalf = nullptr;    // context + lens tables (LensTables::halfTables)
  const std::uint32_t* lensFineWords = nullptr;  // per fine block, 3 bits per table (LensTables::fineWords)
  bool packets = true;   // SIMD tiles: march in ray packets where packetsApply() holds
  Rgba8* out = nullptr;  // renderWidth x renderHeight, row-major
  int tileW = 16, tileH = 16;
  int tilesX = 0, tilesY = 0;
};

struct TileStats {
  std::uint64_t rays = 0, samples = 0, skipped = 0, shaded = 0;
  std::uint64_t packetRays = 0;  // of rays: those the ray packets marched
};

// Renders tiles [tile0, tile1) (row-major tile order) into job.out.
using TileFn = void (*)(const TileJob& job, int tile0, int tile1, TileStats& stats);

enum class Isa : int { Scalar = 0, Avx2 = 1, Avx512 = 2 };

void renderTilesScalar(const TileJob&, int, int, TileStats&);
#if defined(LAYERLENS_HAVE_AVX2_TILES)
void renderTilesAvx2(const TileJob&, int, int, TileStats&);
#endif
#if defined(LAYERLENS_HAVE_AVX512_TILES)
void renderTilesAvx512(const TileJob&, int, int, TileStats&);
#endif

}  // namespace ll::render::detail
