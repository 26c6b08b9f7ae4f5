#pragma once
// The tile body, compiled once per instruction set (included by tiles_<isa>.cpp only, each
// with its own -m flags). Everything below the entry point is inlined into it (flatten), so no
// out-of-line copy of a kernel function built for AVX-512 can be picked by the linker for code
// that runs on a machine without it.
#include <type_traits>

#include "render/cpu/packet_march.hpp"
#include "render/cpu/tile_job.hpp"
#include "render/kernel/march.hpp"
#include "render/kernel/volume_prep.hpp"

namespace ll::render::detail {
namespace {

// One function per (sampler, classifier) variant, everything inlined into it: internal linkage
// (anonymous namespace), so the per-ISA copies cannot collide, and each variant's hot loop gets
// the registers to itself (flattening all variants into the entry point spilled them).
template <class Sampler, class Classifier>
__attribute__((flatten, noinline)) void tilesBody(const TileJob& job, const Sampler& sampler, const Classifier& classifier, int tile0,
                      int tile1, TileStats& st) {
  const FrameParams& f = job.frame;
  for (int tile = tile0; tile < tile1; ++tile) {
    int tx = tile % job.tilesX, ty = tile / job.tilesX;
    int x0 = tx * job.tileW, y0 = ty * job.tileH;
    int x1 = x0 + job.tileW < f.renderWidth ? x0 + job.tileW : f.renderWidth;
    int y1 = y0 + job.tileH < f.renderHeight ? y0 + job.tileH : f.renderHeight;
    for (int y = y0; y < y1; ++y) {
      Rgba8* row = job.out + std::size_t(y) * std::size_t(f.renderWidth);
      for (int x = x0; x < x1; ++x) {
        RayResult r;
        Rgbaf c = renderPixel(f, sampler, classifier, job.grid, x, y, &r);
        row[x] = Rgba8{unitToByte(c.r), unitToByte(c.g), unitToByte(c.b), unitToByte(c.a)};
        st.samples += r.samples;
        st.skipped += r.skipped;
        st.shaded += r.shaded;
      }
    }
    st.rays += std::uint64_t(x1 - x0) * std::uint64_t(y1 - y0);
  }
}

// Lens and label-aware variants of the scalar march (the reference; the SIMD units take ray
// packets for them where packetsApply holds).
template <class T, class Base>
inline void tilesSampled(const TileJob& job, const Base& base, int tile0, int tile1, TileStats& st) {
  if (job.labelAware) {
    LabeledSampler<T, Base> s{base, job.labels};
    if (job.useLens) tilesBody(job, s, job.lens, tile0, tile1, st);
    else tilesBody(job, s, job.classifier, tile0, tile1, st);
  } else if (job.useLens) {
    tilesBody(job, base, job.lens, tile0, tile1, st);
  } else {
    tilesBody(job, base, job.classifier, tile0, tile1, st);
  }
}

template <class T>
inline void tilesTyped(const TileJob& job, int tile0, int tile1, TileStats& st) {
#if defined(__AVX2__)
  if (packetsApply<T>(job)) {  // ray packets (packet_march.hpp)
    const std::uint64_t rays0 = st.rays;
    tilesPacketFor<T>(job, tile0, tile1, st);
    st.packetRays += st.rays - rays0;
    return;
  }
#endif
  GridShape shape{job.volume.nx, job.volume.ny, job.volume.nz};
  const T* data = static_cast<const T*>(job.volume.data);
  if (job.gradientMode == GradientMode::Precomputed && job.gradients.data && job.gradients.hasValue && job.frame.shading) {
    PackedSampler<T> s{data, shape, job.volume.slope, job.volume.intercept, job.gradients};
    tilesSampled<T>(job, s, tile0, tile1, st);
  } else if (job.gradientMode == GradientMode::Precomputed && job.compactGradients.data) {
    CompactGradientSampler<T> s{data, shape, job.volume.slope, job.volume.intercept, job.compactGradients};
    tilesSampled<T>(job, s, tile0, tile1, st);
  } else if (job.gradientMode == GradientMode::Precomputed && job.gradients.data) {
    PrecomputedGradientSampler<T> s{data, shape, job.volume.slope, job.volume.intercept, job.gradients};
    tilesSampled<T>(job, s, tile0, tile1, st);
  } else {
    TrilinearSampler<T> s{data, shape, job.volume.slope, job.volume.intercept, job.modelGradFromVoxelGrad};
    tilesSampled<T>(job, s, tile0, tile1, st);
  }
}

}  // namespace

#define LL_DEFINE_TILE_FN(NAME)                                                         \
  __attribute__((flatten)) void NAME(const TileJob& job, int tile0, int tile1, TileStats& st) { \
    switch (job.volume.type) {                                                          \
      case VoxelType::UInt8: tilesTyped<std::uint8_t>(job, tile0, tile1, st); break;    \
      case VoxelType::Int16: tilesTyped<std::int16_t>(job, tile0, tile1, st); break;    \
      case VoxelType::UInt16: tilesTyped<std::uint16_t>(job, tile0, tile1, st); break;  \
      case VoxelType::Int32: tilesTyped<std::int32_t>(job, tile0, tile1, st); break;    \
      case VoxelType::Float32: tilesTyped<float>(job, tile0, tile1, st); break;         \
    }                                                                                   \
  }

}  // namespace ll::render::detail
