#pragma once
// Ray packets: the plain CPU path (TF classifier, no lens, no labels, post-classified; 16-bit
// integer volumes) marched kLanes rays at a time in SIMD lanes: 8 with AVX2, 16 with AVX-512.
// Included by tiles_impl.hpp in the AVX2 and AVX-512 tile units only.
//
// Why: one ray at a time, a sample is a long dependent chain (cell, 8 loads, lerps, table,
// Phong) that the core runs almost alone; the scalar march (render/kernel/march.hpp) stays the
// reference, the CUDA kernel and the path for every other variant. Here each lane is a ray at
// its own sample k: the corner loads are gathers, the lerps, table lookup, Phong and Eq. 3
// compositing run on all lanes at once, and a lane whose ray ends (early termination, past the
// box, or no visible brick left) takes the next pixel of the tile range at once, so lanes do not
// idle behind the longest ray of a fixed block.
//
// Same images as the scalar march: every lane takes the same sample positions t_k (makeRay,
// clipToBox and beginMarch's formulas, in SIMD in RayQueue; empty-space skipping jumps only over
// zero opacity, like nextSegment() in march.hpp, but over three levels and vectorised), the same
// trilinear and table formulas in the same order and the same stopping rule; FMA contraction
// and the binary16 colour table change the last bits (tests/render: CpuRenderer.SimdLevels-
// AgreeWithScalar, Packets.AgreeWithScalarOnTheCt, Packets.UnsignedVolumeAndRaggedTiles).
#if defined(__AVX2__)
// GCC 12's AVX-512 intrinsics start from _mm512_undefined_*(), which -Wmaybe-uninitialized
// reports once inlined (GCC bug 105593, fixed in GCC 13); the warning points into the header.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

#include <cstdint>

#include "render/cpu/tile_job.hpp"
#include "render/kernel/march.hpp"
#include "render/kernel/volume_prep.hpp"

namespace ll::render::detail {
namespace {

#if defined(__AVX512F__)
constexpr int kLanes = 16;
typedef float VF __attribute__((vector_size(64)));
typedef std::int32_t VI __attribute__((vector_size(64)));
typedef std::uint32_t VU __attribute__((vector_size(64)));
inline unsigned laneBits(VI m) { return unsigned(_mm512_movepi32_mask(__m512i(m))); }
inline VF vsqrt(VF v) { return VF(_mm512_sqrt_ps(__m512(v))); }
inline VF vceil(VF v) { return VF(_mm512_roundscale_ps(__m512(v), _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC)); }
inline VI gatherBytes(const std::uint8_t* base, VI idx) { return VI(_mm512_i32gather_epi32(__m512i(idx), base, 1)) & 0xff; }
// 32 bits at base + 2 * idx bytes: two neighbouring 16-bit voxels.
inline VI gatherPairs(const void* base, VI idx) { return VI(_mm512_i32gather_epi32(__m512i(idx), base, 2)); }
// binary16 -> float of the low / high 16 bits of each lane.
inline VF halfLow(VI w) { return VF(_mm512_cvtph_ps(_mm512_cvtepi32_epi16(__m512i(w)))); }
inline VF halfHigh(VI w) { return VF(_mm512_cvtph_ps(_mm512_cvtepi32_epi16(_mm512_srli_epi32(__m512i(w), 16)))); }
// The 8-byte record rec[idx] (4 x int16) of every lane: lo = its first 32 bits, hi = the rest.
inline void gatherRecords(const std::int16_t* rec, VI idx, VI& lo, VI& hi) {
  const __m512i i = __m512i(idx);
  const __m512i g0 = _mm512_i32gather_epi64(_mm512_castsi512_si256(i), rec, 8);
  const __m512i g1 = _mm512_i32gather_epi64(_mm512_extracti64x4_epi64(i, 1), rec, 8);
  const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i odd = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
  lo = VI(_mm512_permutex2var_epi32(g0, even, g1));
  hi = VI(_mm512_permutex2var_epi32(g0, odd, g1));
}
#else
constexpr int kLanes = 8;
typedef float VF __attribute__((vector_size(32)));
typedef std::int32_t VI __attribute__((vector_size(32)));
typedef std::uint32_t VU __attribute__((vector_size(32)));
inline unsigned laneBits(VI m) { return unsigned(_mm256_movemask_ps(__m256(m))); }
inline VF vsqrt(VF v) { return VF(_mm256_sqrt_ps(__m256(v))); }
inline VF vceil(VF v) { return VF(_mm256_ceil_ps(__m256(v))); }
inline VI gatherBytes(const std::uint8_t* base, VI idx) {
  return VI(_mm256_i32gather_epi32(reinterpret_cast<const int*>(base), __m256i(idx), 1)) & 0xff;
}
inline VI gatherPairs(const void* base, VI idx) {
  return VI(_mm256_i32gather_epi32(static_cast<const int*>(base), __m256i(idx), 2));
}
inline VF halfOf(VI w16) {  // w16: values < 2^16
  const __m256i t = __m256i(w16);
  return VF(_mm256_cvtph_ps(_mm_packus_epi32(_mm256_castsi256_si128(t), _mm256_extracti128_si256(t, 1))));
}
inline VF halfLow(VI w) { return halfOf(w & 0xffff); }
inline VF halfHigh(VI w) { return halfOf(VI(_mm256_srli_epi32(__m256i(w), 16))); }
inline void gatherRecords(const std::int16_t* rec, VI idx, VI& lo, VI& hi) {
  const __m256i i = __m256i(idx);
  const auto* q = reinterpret_cast<const long long*>(rec);
  const __m256 a = __m256(_mm256_i32gather_epi64(q, _mm256_castsi256_si128(i), 8));
  const __m256 b = __m256(_mm256_i32gather_epi64(q, _mm256_extracti128_si256(i, 1), 8));
  // Per 128-bit half: [a0 a2 b0 b2] (the low words) and [a1 a3 b1 b3]; then fix the order of
  // the 64-bit chunks (l0l1 l4l5 l2l3 l6l7 -> l0l1 l2l3 l4l5 l6l7).
  lo = VI(_mm256_permute4x64_epi64(__m256i(_mm256_shuffle_ps(a, b, _MM_SHUFFLE(2, 0, 2, 0))), _MM_SHUFFLE(3, 1, 2, 0)));
  hi = VI(_mm256_permute4x64_epi64(__m256i(_mm256_shuffle_ps(a, b, _MM_SHUFFLE(3, 1, 3, 1))), _MM_SHUFFLE(3, 1, 2, 0)));
}
#endif

inline VF splat(float v) { return VF{} + v; }
inline VI splati(int v) { return VI{} + v; }
inline VF toF(VI v) { return __builtin_convertvector(v, VF); }
inline VI toI(VF v) { return __builtin_convertvector(v, VI); }  // truncation, as int(float)
inline VF vlerp(VF a, VF b, VF t) { return a + (b - a) * t; }     // klerp
inline VF vmin(VF a, VF b) { return a < b ? a : b; }
inline VI vmini(VI a, VI b) { return a < b ? a : b; }
inline VI vmaxi(VI a, VI b) { return a > b ? a : b; }
inline VF vmax(VF a, VF b) { return a > b ? a : b; }
// clamp to [0, hi] with a NaN going to 0 (the scalar cell clamps first for the same reason).
inline VF vclamp0(VF v, float hi) { v = v > 0.f ? v : 0.f; return v < hi ? v : hi; }
inline VF low16(VI pair, bool isSigned) {
  return toF(isSigned ? (pair << 16) >> 16 : pair & 0xffff);
}
inline VF high16(VI pair, bool isSigned) {
  return toF(isSigned ? pair >> 16 : (pair >> 16) & 0xffff);
}

// The pixels of tiles [tile0, tile1) in blocks of 4 x (kLanes / 4), so the rays in flight stay
// close together on screen (and in the volume).
struct PixelStream {
  static constexpr int kBw = 4, kBh = kLanes / 4;
  const TileJob& job;
  int tile, tileEnd;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0, bx = 0, by = 0, j = kBw * kBh;
  std::uint64_t pixels = 0;
  PixelStream(const TileJob& jb, int t0, int t1) : job(jb), tile(t0 - 1), tileEnd(t1) {}
  bool next(int& x, int& y) {
    for (;;) {
      while (j < kBw * kBh) {
        int xx = bx + j % kBw, yy = by + j / kBw;
        ++j;
        if (xx < x1 && yy < y1) { x = xx; y = yy; ++pixels; return true; }
      }
      j = 0;
      bx += kBw;
      if (bx >= x1) { bx = x0; by += kBh; }
      if (by >= y1) {  // next tile
        if (++tile >= tileEnd) { j = kBw * kBh; return false; }
        int tx = tile % job.tilesX, ty = tile / job.tilesX;
        x0 = tx * job.tileW; y0 = ty * job.tileH;
        x1 = x0 + job.tileW < job.frame.renderWidth ? x0 + job.tileW : job.frame.renderWidth;
        y1 = y0 + job.tileH < job.frame.renderHeight ? y0 + job.tileH : job.frame.renderHeight;
        bx = x0; by = y0;
      }
    }
  }
};

// The next rays that hit the volume box, made kLanes pixels at a time in SIMD (makeRay,
// clipToBox and beginMarch of the kernel, the same formulas in the same order); pixels whose
// ray misses the box get the background at once.
struct RayQueue {
  float ox[kLanes], oy[kLanes], oz[kLanes], dx[kLanes], dy[kLanes], dz[kLanes];
  float ix[kLanes], iy[kLanes], iz[kLanes], t0[kLanes];
  int kEnd[kLanes], px[kLanes], py[kLanes];
  int n = 0, next = 0;

  // Refills the queue from the stream; false when the stream is out of pixels.
  bool fill(const FrameParams& f, PixelStream& pixels, Rgba8* out) {
    n = next = 0;
    while (n == 0) {
      int xs[kLanes], ys[kLanes], m = 0;
      while (m < kLanes && pixels.next(xs[m], ys[m])) ++m;
      if (m == 0) return false;
      for (int l = m; l < kLanes; ++l) { xs[l] = xs[0]; ys[l] = ys[0]; }
      VI xi, yi;
      for (int l = 0; l < kLanes; ++l) { xi[l] = xs[l]; yi[l] = ys[l]; }
      const Camera& c = f.camera;
      const VF rpx = (toF(xi) + 0.5f) * f.pixelScale, rpy = (toF(yi) + 0.5f) * f.pixelScale;
      const float aspect = float(c.width) / float(c.height);
      const VF sx = (2.f * rpx / float(c.width) - 1.f) * aspect;
      const VF sy = 1.f - 2.f * rpy / float(c.height);
      VF wox, woy, woz, wdx, wdy, wdz;
      if (c.projection == Projection::Perspective) {
        wox = splat(c.position.x); woy = splat(c.position.y); woz = splat(c.position.z);
        const VF a = sx * c.tanHalfFovY, b = sy * c.tanHalfFovY;
        const VF vx = c.forward.x + c.right.x * a + c.up.x * b, vy = c.forward.y + c.right.y * a + c.up.y * b,
                 vz = c.forward.z + c.right.z * a + c.up.z * b;
        const VF len = vsqrt(vx * vx + vy * vy + vz * vz);  // knormalize
        const VF inv = len > 0.f ? 1.f / len : 0.f;
        wdx = vx * inv; wdy = vy * inv; wdz = vz * inv;
      } else {
        const VF a = sx * c.orthoHalfHeight, b = sy * c.orthoHalfHeight;
        wox = c.position.x + c.right.x * a + c.up.x * b;
        woy = c.position.y + c.right.y * a + c.up.y * b;
        woz = c.position.z + c.right.z * a + c.up.z * b;
        wdx = splat(c.forward.x); wdy = splat(c.forward.y); wdz = splat(c.forward.z);
      }
      const auto& M = f.voxelFromWorld.m;
      const VF o[3] = {M[0][0] * wox + M[0][1] * woy + M[0][2] * woz + M[0][3],
                       M[1][0] * wox + M[1][1] * woy + M[1][2] * woz + M[1][3],
                       M[2][0] * wox + M[2][1] * woy + M[2][2] * woz + M[2][3]};
      const VF d[3] = {M[0][0] * wdx + M[0][1] * wdy + M[0][2] * wdz, M[1][0] * wdx + M[1][1] * wdy + M[1][2] * wdz,
                       M[2][0] * wdx + M[2][1] * wdy + M[2][2] * wdz};
      // clipToBox
      VF tIn = splat(0.f), tOut = splat(3.0e38f);
      VI hit = splati(-1);
      VF inv[3];
      for (int a = 0; a < 3; ++a) {
        const float h = f.boxHi[a];
        const VI zero = d[a] == 0.f;
        hit &= ~(zero & ((o[a] < 0.f) | (o[a] > h)));
        inv[a] = zero ? 0.f : 1.f / (zero ? 1.f : d[a]);
        const VF ta = (0.f - o[a]) * inv[a], tb = (h - o[a]) * inv[a];
        const VI sw = ta > tb;
        const VF lo = sw ? tb : ta, hi = sw ? ta : tb;
        tIn = zero ? tIn : vmax(tIn, lo);
        tOut = zero ? tOut : vmin(tOut, hi);
      }
      hit &= tOut >= tIn;
      // beginMarch: the pixel's jitter (pixelJitter), the first and last sample.
      VF ts = tIn;
      if (f.jitter) {
        VU hx = VU(toI(rpx)), hy = VU(toI(rpy));
        VU hh = hx * 0x8da6b343u ^ hy * 0xd8163841u;
        hh ^= hh >> 16;
        hh *= 0x7feb352du;
        hh ^= hh >> 15;
        hh *= 0x846ca68bu;
        hh ^= hh >> 16;
        ts = tIn + toF(VI(hh >> 8)) * (1.f / 16777216.f) * f.stepMm;
      }
      hit &= ~(ts > tOut);
      const VI ke = toI((tOut - ts) / f.stepMm);
      unsigned hits = laneBits(hit) & ((1u << m) - 1u);
      for (int l = 0; l < m; ++l) {
        if (!(hits >> l & 1u)) {  // misses the box: the background
          Rgbaf bg = overBackground(Rgbaf{0.f, 0.f, 0.f, 0.f}, f.background);
          out[std::size_t(ys[l]) * std::size_t(f.renderWidth) + std::size_t(xs[l])] =
              Rgba8{unitToByte(bg.r), unitToByte(bg.g), unitToByte(bg.b), unitToByte(bg.a)};
          continue;
        }
        ox[n] = o[0][l]; oy[n] = o[1][l]; oz[n] = o[2][l];
        dx[n] = d[0][l]; dy[n] = d[1][l]; dz[n] = d[2][l];
        ix[n] = inv[0][l]; iy[n] = inv[1][l]; iz[n] = inv[2][l];
        t0[n] = ts[l];
        kEnd[n] = ke[l];
        px[n] = xs[l];
        py[n] = ys[l];
        ++n;
      }
    }
    return true;
  }
};

// Can tilesPacket render this job (else the scalar march does)?
template <class T>
inline bool packetsApply(const TileJob& job) {
  const VolumeView& v = job.volume;
  const bool packed = job.frame.shading;
  if (!job.packets || job.useLens || job.labelAware || job.classifier.preintegrated) return false;
  // Clip planes shorten rays in the kernel's clipToBox; the packets' own box clip has none: scalar march.
  if (job.frame.clipCount > 0) return false;
  if (v.nx < 2 || v.ny < 2 || v.nz < 2) return false;
  // Indices are 32-bit lanes (gathers scale them by 2 or 8 bytes).
  if (double(v.nx) * double(v.ny) * double(v.nz) >= 2147483647.0) return false;
  if (job.classifier.table.size < 2 || job.tfHalf == nullptr) return false;
  // Skipping here reads the three-level flags of the fine grid (skip_grid.hpp).
  if (job.frame.skipping && job.grid.valid() && job.grid.fineFlags == nullptr) return false;
  if (packed) return job.gradientMode == GradientMode::Precomputed && job.gradients.data && job.gradients.hasValue;
  return true;
}

// kPacked: value and gradient from the 8-byte records (as PackedSampler, shading on); else the
// value from the plain volume (as TrilinearSampler::sample, shading off).
template <class T, bool kPacked>
__attribute__((flatten, noinline)) void tilesPacket(const TileJob& job, int tile0, int tile1, TileStats& st) {
  static_assert(sizeof(T) == 2, "packets gather 16-bit voxels");
  constexpr bool kSigned = T(-1) < T(0);
  const FrameParams& f = job.frame;
  const T* data = static_cast<const T*>(job.volume.data);
  const int nx = job.volume.nx, ny = job.volume.ny, nz = job.volume.nz;
  const int oy = nx, oz = nx * ny;
  const float slope = job.volume.slope, intercept = job.volume.intercept;
  const GradientGridView& gr = job.gradients;
  const TfTableView& tf = job.classifier.table;
  const auto* tfHalf = reinterpret_cast<const std::int16_t*>(job.tfHalf);  // 4 x binary16 per entry
  const float tfLo = tf.lo, tfScale = tf.scale(), tfLast = float(tf.size - 1);
  const int tfMaxI = tf.size - 2;
  const bool skip = f.skipping && job.grid.valid();
  const int phongN = int(f.phong.power);
  const bool phongInt = float(phongN) == f.phong.power && phongN >= 0 && phongN <= 256;  // as kpow

  // Lane state: the ray (origin, direction, its inverse, first sample t0, last sample kEnd), its
  // current sample k and accumulated colour. A lane with k > kEnd, or terminated early (done),
  // takes the next pixel.
  VF ox{}, oy_{}, oz_{}, dx{}, dy{}, dz{}, idx_{}, idy{}, idz{}, t0{}, accR{}, accG{}, accB{}, accA{};
  VI k{}, kEnd = splati(-1);
  int pxX[kLanes], pxY[kLanes];
  bool hasRay[kLanes] = {};
  VI skippedLanes{};  // per lane, summed at the end
  const SkipGridView& grid = job.grid;
  const float F = float(grid.fineSize), B = float(grid.brickSize), C = float(grid.coarseSize);
  std::uint64_t samples = 0, shaded = 0;
  unsigned live = (1u << kLanes) - 1u, done = 0;  // done: terminated early
  PixelStream pixels(job, tile0, tile1);
  RayQueue queue;

  auto writePixel = [&](int l) {
    Rgbaf c = overBackground(Rgbaf{accR[l], accG[l], accB[l], accA[l]}, f.background);
    job.out[std::size_t(pxY[l]) * std::size_t(f.renderWidth) + std::size_t(pxX[l])] =
        Rgba8{unitToByte(c.r), unitToByte(c.g), unitToByte(c.b), unitToByte(c.a)};
  };
  // Finishes lane l's ray and starts the next pixel's (the same ray and span as renderPixel).
  auto refill = [&](int l) {
    if (hasRay[l]) writePixel(l);
    done &= ~(1u << l);
    hasRay[l] = false;
    accR[l] = accG[l] = accB[l] = accA[l] = 0.f;
    k[l] = 0;
    kEnd[l] = -1;
    if (queue.next < queue.n || queue.fill(f, pixels, job.out)) {
      const int q = queue.next++;
      ox[l] = queue.ox[q]; oy_[l] = queue.oy[q]; oz_[l] = queue.oz[q];
      dx[l] = queue.dx[q]; dy[l] = queue.dy[q]; dz[l] = queue.dz[q];
      idx_[l] = queue.ix[q]; idy[l] = queue.iy[q]; idz[l] = queue.iz[q];
      t0[l] = queue.t0[q];
      kEnd[l] = queue.kEnd[q];
      pxX[l] = queue.px[q];
      pxY[l] = queue.py[q];
      hasRay[l] = true;
      return;
    }
    live &= ~(1u << l);
  };

  for (;;) {
    unsigned need = (~laneBits(k <= kEnd) | done) & live;
    while (need) {
      int l = __builtin_ctz(need);
      need &= need - 1u;
      refill(l);
    }
    if (!live) break;
    // Empty-space skipping, all lanes at once (the scalar march's nextSegment, vectorised, over
    // three levels): one gather of the flags of the sample's fine block says whether the fine
    // block, its brick and its coarse block are empty; a lane in an empty fine block jumps to
    // the exit of the largest empty block around it instead of sampling this round. The bricks'
    // ranges have a 1-voxel border and the fine blocks' cover exactly the voxels their points
    // interpolate from (cpu_renderer.cpp, kFineBorder), so the jumped samples have zero opacity.
    VI act = k <= kEnd;
    const VF t = t0 + toF(k) * f.stepMm;
    const VF rx = ox + dx * t, ry = oy_ + dy * t, rz = oz_ + dz * t;
    if (skip) {
      // (Bounded so the block indices fit an int even for a degenerate ray: an out-of-range
      // float-to-int conversion gives INT_MIN, which the clamps below would not catch.)
      const VF px = vclamp0(rx, 1.0e9f), py = vclamp0(ry, 1.0e9f), pz = vclamp0(rz, 1.0e9f);
      const VI fi = vmini(toI(px * grid.invFineSize), splati(grid.fbx - 1));
      const VI fj = vmini(toI(py * grid.invFineSize), splati(grid.fby - 1));
      const VI fk = vmini(toI(pz * grid.invFineSize), splati(grid.fbz - 1));
      const VI flags = gatherBytes(grid.fineFlags, (fk * grid.fby + fj) * grid.fbx + fi);
      const VI empty = act & ((flags & 1) == 0);
      if (laneBits(empty)) {
        const VI coarseEmpty = (flags & 4) == 0, brickEmpty = (flags & 2) == 0;
        const VF g = coarseEmpty ? splat(C) : (brickEmpty ? splat(B) : splat(F));
        const VF ig = coarseEmpty ? splat(grid.invCoarseSize) : (brickEmpty ? splat(grid.invBrickSize) : splat(grid.invFineSize));
        // exitDistance() of that block.
        const VF lx = toF(toI(px * ig)) * g, ly = toF(toI(py * ig)) * g, lz = toF(toI(pz * ig)) * g;
        const VF tx = idx_ > 0.f ? (lx + g - ox) * idx_ : (idx_ < 0.f ? (lx - ox) * idx_ : 3.0e38f);
        const VF ty = idy > 0.f ? (ly + g - oy_) * idy : (idy < 0.f ? (ly - oy_) * idy : 3.0e38f);
        const VF tz = idz > 0.f ? (lz + g - oz_) * idz : (idz < 0.f ? (lz - oz_) * idz : 3.0e38f);
        const VF tb = vmin(tx, vmin(ty, tz));
        // The first sample past the block (at least the next one; at most past the ray's end).
        VI kn = toI(vceil(vmin((tb - t0) / f.stepMm, splat(2.0e9f))));
        kn = vmini(vmaxi(kn, k + 1), kEnd + 1);
        skippedLanes += empty ? kn - k : 0;
        k = empty ? kn : k;
        act &= ~empty;
        if (!laneBits(act)) continue;  // every lane jumped: no sampling this round
      }
    }
    const unsigned actBits = laneBits(act);
    samples += std::uint64_t(__builtin_popcount(actBits));

    // The cell (GridShape::cell): clamp, floor, fractions.
    const VF x = vclamp0(rx, float(nx - 1)), y = vclamp0(ry, float(ny - 1)), z = vclamp0(rz, float(nz - 1));
    const VI i = vmini(toI(x), splati(nx - 2)), j = vmini(toI(y), splati(ny - 2)), kk = vmini(toI(z), splati(nz - 2));
    const VF fx = x - toF(i), fy = y - toF(j), fz = z - toF(kk);
    const VI base = (kk * ny + j) * nx + i;

    VF value, gx{}, gy{}, gz{};
    if constexpr (kPacked) {
      {
        // Prefetch the four record lines of each lane's next sample: the gathers below wait on
        // memory otherwise (the records are 8 bytes a voxel, 56 MB for the CT; measured ~8 %
        // less time per shaded CT frame).
        const VF tn = t + f.stepMm;
        const VI ni = vmini(toI(vclamp0(ox + dx * tn, float(nx - 1))), splati(nx - 2));
        const VI nj = vmini(toI(vclamp0(oy_ + dy * tn, float(ny - 1))), splati(ny - 2));
        const VI nk = vmini(toI(vclamp0(oz_ + dz * tn, float(nz - 1))), splati(nz - 2));
        const VI nb = (nk * ny + nj) * nx + ni;
        for (int l = 0; l < kLanes; ++l) {
          const char* q = reinterpret_cast<const char*>(gr.data + std::int64_t(nb[l]) * 4);
          _mm_prefetch(q, _MM_HINT_T0);
          _mm_prefetch(q + std::int64_t(oy) * 8, _MM_HINT_T0);
          _mm_prefetch(q + std::int64_t(oz) * 8, _MM_HINT_T0);
          _mm_prefetch(q + std::int64_t(oz + oy) * 8, _MM_HINT_T0);
        }
      }
      // trilinearRecords4: per x side, lerp in y then z; then in x.
      VF m[2][4];
      for (int side = 0; side < 2; ++side) {
        const VI b = base + side;
        VI lo00, hi00, lo10, hi10, lo01, hi01, lo11, hi11;
        gatherRecords(gr.data, b, lo00, hi00);
        gatherRecords(gr.data, b + oy, lo10, hi10);
        gatherRecords(gr.data, b + oz, lo01, hi01);
        gatherRecords(gr.data, b + oz + oy, lo11, hi11);
        auto yz = [&](VI c00, VI c10, VI c01, VI c11, bool high) {
          VF a = high ? vlerp(high16(c00, true), high16(c10, true), fy) : vlerp(low16(c00, true), low16(c10, true), fy);
          VF e = high ? vlerp(high16(c01, true), high16(c11, true), fy) : vlerp(low16(c01, true), low16(c11, true), fy);
          return vlerp(a, e, fz);
        };
        m[side][0] = yz(lo00, lo10, lo01, lo11, false);
        m[side][1] = yz(lo00, lo10, lo01, lo11, true);
        m[side][2] = yz(hi00, hi10, hi01, hi11, false);
        m[side][3] = yz(hi00, hi10, hi01, hi11, true);
      }
      gx = vlerp(m[0][0], m[1][0], fx) * gr.scale;
      gy = vlerp(m[0][1], m[1][1], fx) * gr.scale;
      gz = vlerp(m[0][2], m[1][2], fx) * gr.scale;
      value = (vlerp(m[0][3], m[1][3], fx) + gr.valueOffset) * slope + intercept;
    } else {
      // trilinearStored: x first (each gather brings a voxel and its +x neighbour), then y, z.
      const VI p00 = gatherPairs(data, base), p10 = gatherPairs(data, base + oy);
      const VI p01 = gatherPairs(data, base + oz), p11 = gatherPairs(data, base + oz + oy);
      const VF a = vlerp(low16(p00, kSigned), high16(p00, kSigned), fx);
      const VF b = vlerp(low16(p10, kSigned), high16(p10, kSigned), fx);
      const VF e = vlerp(low16(p01, kSigned), high16(p01, kSigned), fx);
      const VF g = vlerp(low16(p11, kSigned), high16(p11, kSigned), fx);
      value = vlerp(vlerp(a, b, fy), vlerp(e, g, fy), fz) * slope + intercept;
    }

    // Classification (TfTableView::lookupScaled) from the binary16 copy of the table: one
    // 8-byte entry per lookup, 4 gathers of 8 bytes rather than 8 of 4. Alpha first; the
    // colours only if a lane is visible.
    VF ti = vclamp0((value - tfLo) * tfScale, tfLast);
    const VI ii = vmini(toI(ti), splati(tfMaxI));
    const VF fr = ti - toF(ii);
    VI lo0, hi0, lo1, hi1;
    gatherRecords(tfHalf, ii, lo0, hi0);
    gatherRecords(tfHalf, ii + 1, lo1, hi1);
    VF alpha = vlerp(halfHigh(hi0), halfHigh(hi1), fr);
    const VI vis = act & (alpha > 0.f);
    const unsigned visBits = laneBits(vis);
    if (!visBits) { k -= act; continue; }
    VF r = vlerp(halfLow(lo0), halfLow(lo1), fr);
    VF g = vlerp(halfHigh(lo0), halfHigh(lo1), fr);
    VF bl = vlerp(halfLow(hi0), halfLow(hi1), fr);
    alpha = vis ? alpha : 0.f;
    if (f.shading) {
      // shadePhong, all lanes: a zero gradient is the unlit colour (w = 0, no specular).
      shaded += std::uint64_t(__builtin_popcount(visBits));
      const VF len = vsqrt(gx * gx + gy * gy + gz * gz);
      const VI lit = len > 0.f;
      const VF safeLen = lit ? len : 1.f;
      VF w = f.gradientRefInv > 0.f ? vmin(len * f.gradientRefInv, splat(1.f)) : splat(1.f);
      w = lit ? w : 0.f;
      VF dot = gx * f.lightModel.x + gy * f.lightModel.y + gz * f.lightModel.z;
      dot = dot < 0.f ? -dot : dot;
      const VF nl = lit ? dot / safeLen : 0.f;
      const VF diffuse = f.phong.ambient + f.phong.diffuse * (w * nl + (1.f - w));
      VF pw;
      if (phongInt) {
        pw = splat(1.f);
        VF bsq = nl;
        for (int n = phongN; n; n >>= 1) {
          if (n & 1) pw *= bsq;
          bsq *= bsq;
        }
      } else {
        for (int l = 0; l < kLanes; ++l) pw[l] = kpow(nl[l], f.phong.power);
      }
      const VF spec = w * f.phong.specular * pw;
      r = vmin(r * diffuse + spec, splat(1.f));
      g = vmin(g * diffuse + spec, splat(1.f));
      bl = vmin(bl * diffuse + spec, splat(1.f));
    }
    // Eq. 3 (compositeFrontToBack).
    const VF wgt = (1.f - accA) * alpha;
    accR += wgt * r;
    accG += wgt * g;
    accB += wgt * bl;
    accA += wgt;
    done |= laneBits(act & (accA >= f.earlyTermination));
    k -= act;  // act is -1 on active lanes: k + 1
  }
  st.samples += samples;
  for (int l = 0; l < kLanes; ++l) st.skipped += std::uint64_t(skippedLanes[l]);
  st.shaded += shaded;
  st.rays += pixels.pixels;
}

}  // namespace
}  // namespace ll::render::detail
#endif  // __AVX2__
