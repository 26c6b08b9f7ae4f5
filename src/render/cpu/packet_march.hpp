#pragma once
// Ray packets: the CPU's march for every mode (plain, lenses, label-aware, pre-integrated;
// uint8 / int16 / uint16 / float32 volumes) kLanes rays at a time in SIMD lanes: 8 with AVX2,
// 16 with AVX-512. Included by tiles_impl.hpp in the AVX2 and AVX-512 tile units only;
// packetsApply() says which jobs (int32 volumes stay on the scalar march). Shaded frames take
// the gradient from the 8-byte records or, for big volumes, the 4-byte compact gradients
// (interpolateCompact), or without a grid on the fly (fieldGradientLane).
//
// Why: one ray at a time, a sample is a long dependent chain (cell, 8 loads, lerps, table,
// Phong) that the core runs almost alone; the scalar march (render/kernel/march.hpp) stays the
// reference and the CUDA kernel. Here each lane is a ray at its own sample k: the loads are
// gathers or per-lane loads, and the per-sample math is render/kernel/lanes.hpp's, the same functions the scalar
// march calls, instantiated on VecLane. A lane whose ray ends (early termination, past the
// box, or no visible brick left) takes the next pixel of the tile range at once, so lanes do not
// idle behind the longest ray of a fixed block.
//
// Same images as the scalar march: every lane takes the same sample positions t_k (RayQueue runs
// the kernel's makeRayLane, clipToBoxLane with the clip planes and beginMarchLane, frame.hpp, on
// VecLane: one copy of the ray set-up for every path; empty-space skipping jumps only over
// zero opacity, like nextSegment() in march.hpp, but over three levels and vectorised), the same
// per-sample functions and the same stopping rule; FMA contraction and the binary16 tables
// change the last bits (tests/render: CpuRenderer.SimdLevelsAgreeWithScalar, Packets.*).
#if defined(__AVX2__)
// GCC 12's AVX-512 intrinsics start from _mm512_undefined_*(), which -Wmaybe-uninitialized
// reports once inlined (GCC bug 105593, fixed in GCC 13); the warning points into the header.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

#include <cstdint>
#include <type_traits>
#include <vector>

#include "render/cpu/tile_job.hpp"
#include "render/kernel/lanes.hpp"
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
// 32 bits at base + idx bytes (uint8 voxels) / base + 4 * idx bytes (float voxels, 32-bit words).
inline VI gatherBytes4(const void* base, VI idx) { return VI(_mm512_i32gather_epi32(__m512i(idx), base, 1)); }
inline VI gatherWords(const void* base, VI idx) { return VI(_mm512_i32gather_epi32(__m512i(idx), base, 4)); }
// binary16 -> float of the low / high 16 bits of each lane.
inline VF halfLow(VI w) { return VF(_mm512_cvtph_ps(_mm512_cvtepi32_epi16(__m512i(w)))); }
inline VF halfHigh(VI w) { return VF(_mm512_cvtph_ps(_mm512_cvtepi32_epi16(_mm512_srli_epi32(__m512i(w), 16)))); }
// The 16 bytes at p + 8 * idx bytes of every lane (two neighbouring 8-byte records or table
// entries), as four 32-bit words per lane: d[w] holds word w of every lane. Plain 128-bit loads
// and a 4 x 4 transpose per 128-bit block (block b holds lanes 4b..4b+3 after the transpose):
// the same data as the record gathers of x and x + 1 gave, with half the loads and no gather
// (gathers were most of a sample's time; measured -13 % CPU time per CT frame with AVX2).
//
// For R rows at once (rows[r]: a cell row's first record, the same lane index idx for each): each
// lane's index leaves the vector once, through memory (the asm keeps GCC from turning the
// reload into one lane extract per row and lane; with AVX2 the CT frame measured 1-3 % faster).
template <int R>
inline void loadPairs(const std::int16_t* const (&rows)[R], VI idx, VI (&d)[R][4]) {
  alignas(64) std::int32_t ix[kLanes];
  _mm512_store_si512(ix, __m512i(idx));
  __asm__("" : "+m"(ix));
  std::int64_t o[kLanes];
  for (int l = 0; l < kLanes; ++l) o[l] = std::int64_t(ix[l]) * 4;
  for (int r = 0; r < R; ++r) {
    auto at = [&](int l) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(rows[r] + o[l])); };
    __m512i x[4];
    for (int i = 0; i < 4; ++i) {
      const __m256i lo = _mm256_inserti128_si256(_mm256_castsi128_si256(at(i)), at(i + 4), 1);
      const __m256i hi = _mm256_inserti128_si256(_mm256_castsi128_si256(at(i + 8)), at(i + 12), 1);
      x[i] = _mm512_inserti64x4(_mm512_castsi256_si512(lo), hi, 1);
    }
    const __m512i t0 = _mm512_unpacklo_epi32(x[0], x[1]), t1 = _mm512_unpacklo_epi32(x[2], x[3]);
    const __m512i t2 = _mm512_unpackhi_epi32(x[0], x[1]), t3 = _mm512_unpackhi_epi32(x[2], x[3]);
    d[r][0] = VI(_mm512_unpacklo_epi64(t0, t1));
    d[r][1] = VI(_mm512_unpackhi_epi64(t0, t1));
    d[r][2] = VI(_mm512_unpacklo_epi64(t2, t3));
    d[r][3] = VI(_mm512_unpackhi_epi64(t2, t3));
  }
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
inline VI gatherBytes4(const void* base, VI idx) {
  return VI(_mm256_i32gather_epi32(static_cast<const int*>(base), __m256i(idx), 1));
}
inline VI gatherWords(const void* base, VI idx) {
  return VI(_mm256_i32gather_epi32(static_cast<const int*>(base), __m256i(idx), 4));
}
inline VF halfOf(VI w16) {  // w16: values < 2^16
  const __m256i t = __m256i(w16);
  return VF(_mm256_cvtph_ps(_mm_packus_epi32(_mm256_castsi256_si128(t), _mm256_extracti128_si256(t, 1))));
}
inline VF halfLow(VI w) { return halfOf(w & 0xffff); }
inline VF halfHigh(VI w) { return halfOf(VI(_mm256_srli_epi32(__m256i(w), 16))); }
template <int R>
inline void loadPairs(const std::int16_t* const (&rows)[R], VI idx, VI (&d)[R][4]) {  // (as the AVX-512 one above)
  alignas(32) std::int32_t ix[kLanes];
  _mm256_store_si256(reinterpret_cast<__m256i*>(ix), __m256i(idx));
  __asm__("" : "+m"(ix));
  std::int64_t o[kLanes];
  for (int l = 0; l < kLanes; ++l) o[l] = std::int64_t(ix[l]) * 4;
  for (int r = 0; r < R; ++r) {
    auto at = [&](int l) { return reinterpret_cast<const __m128i*>(rows[r] + o[l]); };
    __m256i x[4];
    for (int i = 0; i < 4; ++i) x[i] = _mm256_loadu2_m128i(at(i + 4), at(i));
    const __m256i t0 = _mm256_unpacklo_epi32(x[0], x[1]), t1 = _mm256_unpacklo_epi32(x[2], x[3]);
    const __m256i t2 = _mm256_unpackhi_epi32(x[0], x[1]), t3 = _mm256_unpackhi_epi32(x[2], x[3]);
    d[r][0] = VI(_mm256_unpacklo_epi64(t0, t1));
    d[r][1] = VI(_mm256_unpackhi_epi64(t0, t1));
    d[r][2] = VI(_mm256_unpacklo_epi64(t2, t3));
    d[r][3] = VI(_mm256_unpackhi_epi64(t2, t3));
  }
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

// The lane policy of render/kernel/lanes.hpp for kLanes rays: the packets run the kernel's
// per-sample math (cell, trilinear, label-aware value, lookups, lens mix, Phong, Eq. 3) on it.
struct VecLane {
  using F = VF;
  using I = VI;
  using U = VU;
  using M = VI;  // a lane mask: what a comparison of VF gives (0 or -1 per lane)
  static F splat(float v) { return VF{} + v; }
  static I splati(int v) { return VI{} + v; }
  static F toF(I v) { return __builtin_convertvector(v, VF); }
  static I toI(F v) { return __builtin_convertvector(v, VI); }
  static U toU(I v) { return VU(v); }  // the same bits
  static I fromU(U v) { return VI(v); }
  static F sqrt(F v) { return vsqrt(v); }
  static F abs(F v) { return v < 0.f ? -v : v; }
  static bool all(VI m) { return laneBits(m) == (1u << kLanes) - 1u; }
  static bool any(VI m) { return laneBits(m) != 0; }
  static F pow(F x, float p) {  // kpow per lane: repeated squaring for the usual integral powers
    const int n0 = int(p);
    if (float(n0) == p && n0 >= 0 && n0 <= 256) {
      F r = splat(1.f), b = x;
      for (int n = n0; n; n >>= 1) {
        if (n & 1) r *= b;
        b *= b;
      }
      return r;
    }
    F r;
    for (int l = 0; l < kLanes; ++l) r[l] = kpow(x[l], p);
    return r;
  }
};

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

// The pixels of a list (y * renderWidth + x each), in its order.
struct ListStream {
  const TileJob& job;
  const std::vector<int>& list;
  std::size_t at = 0;
  std::uint64_t pixels = 0;
  bool next(int& x, int& y) {
    if (at >= list.size()) return false;
    const int p = list[at++];
    x = p % job.frame.renderWidth;
    y = p / job.frame.renderWidth;
    ++pixels;
    return true;
  }
};

// The next rays that hit the volume box (and keep a span past the clip planes), made kLanes
// pixels at a time by the kernel's ray set-up on VecLane (frame.hpp: makeRayLane,
// clipToBoxLane, beginMarchLane); pixels whose ray misses get the background at once.
struct RayQueue {
  float ox[kLanes], oy[kLanes], oz[kLanes], dx[kLanes], dy[kLanes], dz[kLanes];
  float ix[kLanes], iy[kLanes], iz[kLanes], t0[kLanes];
  float wx[kLanes], wy[kLanes], wz[kLanes], pxf[kLanes], pyf[kLanes];  // world direction, RayContext::px/py
  int kEnd[kLanes], px[kLanes], py[kLanes];
  int n = 0, next = 0;

  // Refills the queue from the stream; false when the stream is out of pixels.
  template <class Stream>
  bool fill(const FrameParams& f, Stream& pixels, Rgba8* out) {
    n = next = 0;
    while (n == 0) {
      int xs[kLanes], ys[kLanes], m = 0;
      while (m < kLanes && pixels.next(xs[m], ys[m])) ++m;
      if (m == 0) return false;
      for (int l = m; l < kLanes; ++l) { xs[l] = xs[0]; ys[l] = ys[0]; }
      VI xi, yi;
      for (int l = 0; l < kLanes; ++l) { xi[l] = xs[l]; yi[l] = ys[l]; }
      RayLane<VecLane> r;
      makeRayLane<VecLane>(f, toF(xi), toF(yi), r);
      VI hit = clipToBoxLane<VecLane>(f, r);
      VF ts;
      VI ke;
      hit &= beginMarchLane<VecLane>(f, r.px, r.py, r.tEnter, r.tExit, ts, ke);
      const VF inv[3] = {inverseLane<VecLane>(r.dv[0]), inverseLane<VecLane>(r.dv[1]), inverseLane<VecLane>(r.dv[2])};
      unsigned hits = laneBits(hit) & ((1u << m) - 1u);
      for (int l = 0; l < m; ++l) {
        if (!(hits >> l & 1u)) {  // misses the box: the background
          Rgbaf bg = overBackground(Rgbaf{0.f, 0.f, 0.f, 0.f}, f.background);
          out[std::size_t(ys[l]) * std::size_t(f.renderWidth) + std::size_t(xs[l])] =
              Rgba8{unitToByte(bg.r), unitToByte(bg.g), unitToByte(bg.b), unitToByte(bg.a)};
          continue;
        }
        ox[n] = r.ov[0][l]; oy[n] = r.ov[1][l]; oz[n] = r.ov[2][l];
        dx[n] = r.dv[0][l]; dy[n] = r.dv[1][l]; dz[n] = r.dv[2][l];
        ix[n] = inv[0][l]; iy[n] = inv[1][l]; iz[n] = inv[2][l];
        t0[n] = ts[l];
        wx[n] = r.dw[0][l]; wy[n] = r.dw[1][l]; wz[n] = r.dw[2][l];
        pxf[n] = r.px[l]; pyf[n] = r.py[l];
        kEnd[n] = ke[l];
        px[n] = xs[l];
        py[n] = ys[l];
        ++n;
      }
    }
    return true;
  }
};

// What a packet sample reads its value (and gradient) from, as the scalar march's samplers do.
enum class PacketValue {
  Records,  // value and gradient from the 8-byte records (PackedSampler; shading on)
  Volume,   // value from the volume (TrilinearSampler::sample), gradient from the records
  Labeled,  // label-aware value from the volume's corners (LabeledSampler), gradient as Volume
};
// How it is classified: the plain table, the pre-integrated table, or the lenses. LensRay takes
// the rays whose table the lenses decide for the whole ray (outside every lens, or inside a
// full-weight lens without a depth range: hard lenses, the centre of a soft one): a per-lane
// table offset and skip mask, no per-sample lens work; it hands the other rays (a soft border,
// a depth range) to Lens, which lays each lens over the ray per sample (classifyLensesLane).
enum class PacketClass { Tf, Preint, LensRay, Lens };

// Can tilesPacket render this job (else the scalar march does)? int32 volumes stay scalar (their
// values do not fit the float lanes exactly, and no scan in use stores them).
template <class T>
inline bool packetsApply(const TileJob& job) {
  constexpr bool kType = std::is_same_v<T, std::uint8_t> || std::is_same_v<T, std::int16_t> ||
                         std::is_same_v<T, std::uint16_t> || std::is_same_v<T, float>;
  if constexpr (!kType) return false;
  const VolumeView& v = job.volume;
  if (!job.packets) return false;
  if (v.nx < 2 || v.ny < 2 || v.nz < 2) return false;
  // Indices are 32-bit lanes (gathers scale them by 1 to 8 bytes).
  if (double(v.nx) * double(v.ny) * double(v.nz) >= 2147483647.0) return false;
  if (job.classifier.table.size < 2 || job.tfHalf == nullptr) return false;
  const bool skip = job.frame.skipping && job.grid.valid();
  // Skipping here reads the three-level flags of the fine grid (skip_grid.hpp).
  if (skip && job.grid.fineFlags == nullptr) return false;
  if (job.useLens && (job.lensHalf == nullptr || (skip && job.lensFineWords == nullptr))) return false;
  if (!job.useLens && job.classifier.preintegrated && (job.preintHalf == nullptr || job.classifier.table.preintSize < 2))
    return false;
  return true;  // (shaded frames without a gradient grid take the gradients on the fly)
}

// A binary16 table's entries (4 x binary16: r g b a) per lane, at a per-lane offset (the lens:
// the table each lane's ray uses); the fetch policy of lanes.hpp's lookups.
struct HalfFetch {
  const std::int16_t* table;
  VI offset;
  void pair(VI i, RgbaL<VF>& a, RgbaL<VF>& b) const {  // entries i and i + 1: 16 bytes per lane
    VI e[1][4];
    const std::int16_t* const rows[1] = {table};
    loadPairs(rows, i + offset, e);
    const VI* d = e[0];
    a = RgbaL<VF>{halfLow(d[0]), halfHigh(d[0]), halfLow(d[1]), halfHigh(d[1])};
    b = RgbaL<VF>{halfLow(d[2]), halfHigh(d[2]), halfLow(d[3]), halfHigh(d[3])};
  }
};

// Each lane's voxel at idx and its +x neighbour (which must exist: x <= nx - 2), as stored values.
template <class T>
inline void gatherPair(const T* data, VI idx, VF& a, VF& b) {
  if constexpr (sizeof(T) == 2) {  // one gather brings a voxel and its +x neighbour
    constexpr bool kSigned = T(-1) < T(0);
    const VI p = gatherPairs(data, idx);
    a = low16(p, kSigned);
    b = high16(p, kSigned);
  } else if constexpr (sizeof(T) == 1) {
    // 32 bits that hold the voxel and its +x neighbour, read at most 2 bytes before the voxel
    // so the read never passes the volume's last byte (the +x neighbour exists), nor its first.
    const VI s = vmaxi(idx - 2, splati(0));
    const VI sh = (idx - s) * 8;
    const VI w = gatherBytes4(data, s);
    a = toF((w >> sh) & 0xff);
    b = toF((w >> (sh + 8)) & 0xff);
  } else {  // float32
    a = VF(gatherWords(data, idx));
    b = VF(gatherWords(data, idx + 1));
  }
}

// The 8 corners (i = x + 2y + 4z) of each lane's cell from the volume, as stored values.
template <class T>
inline void gatherCorners(const T* data, VI base, int oy, int oz, VF v[8]) {
  const VI rows[4] = {base, base + oy, base + oz, base + oz + oy};
  for (int r = 0; r < 4; ++r) gatherPair(data, rows[r], v[2 * r], v[2 * r + 1]);
}

// fieldGradientLane's voxels per lane (the gradients on the fly), read without passing either
// end of the volume (which has at least 8 voxels: packetsApply). one(): 2-byte voxels as the
// upper half of a pair that starts a voxel before, bytes from a 32-bit word that ends at the
// voxel; pair(): a voxel and its +x neighbour (x <= nx - 2 in the packets), gatherPair.
template <class T>
struct VoxelFetch {
  const T* data;
  int nx, ny;
  static constexpr bool kSigned = T(-1) < T(0);
  VF one(VI x, VI y, VI z) const {
    const VI idx = (z * ny + y) * nx + x;
    if constexpr (sizeof(T) == 2) {
      const VI a = vmaxi(idx - 1, splati(0));
      const VI p = gatherPairs(data, a);
      return idx == a ? low16(p, kSigned) : high16(p, kSigned);
    } else if constexpr (sizeof(T) == 1) {
      const VI a = vmaxi(idx - 3, splati(0));
      return toF((gatherBytes4(data, a) >> ((idx - a) * 8)) & 0xff);
    } else {
      return VF(gatherWords(data, idx));
    }
  }
  void pair(VI x, VI y, VI z, VF& a, VF& b) const { gatherPair(data, (z * ny + y) * nx + x, a, b); }
};

// trilinearRecords4 in lanes: per x side, lerp in y then z; then in x. Returns the record's
// three gradient components (scaled) and, when wanted, its 4th (the value minus valueOffset),
// the 8 corners' 4th components (corners[i], i = x + 2y + 4z; needs w) and the corners' labels
// (labels[i]; needs gr.labelBits).
inline void interpolateRecords(const GradientGridView& gr, VI base, int oy, int oz, VF fx, VF fy, VF fz, VF& gx, VF& gy,
                               VF& gz, VF* w, VF* corners = nullptr, VI* labels = nullptr) {
  VF m[2][4];
  // Each row's records at x and x + 1 lie side by side: one 16-byte load per lane and row
  // (rows: +0, +y, +z, +y+z; words 0 and 1 the x record's, 2 and 3 the x + 1 record's).
  VI d[4][4];
  const std::int16_t* const rows[4] = {gr.data, gr.data + std::int64_t(oy) * 4, gr.data + std::int64_t(oz) * 4,
                                       gr.data + std::int64_t(oz + oy) * 4};
  loadPairs(rows, base, d);
  for (int side = 0; side < 2; ++side) {
    const VI &lo00 = d[0][2 * side], &hi00 = d[0][2 * side + 1], &lo10 = d[1][2 * side], &hi10 = d[1][2 * side + 1];
    const VI &lo01 = d[2][2 * side], &hi01 = d[2][2 * side + 1], &lo11 = d[3][2 * side], &hi11 = d[3][2 * side + 1];
    auto yz = [&](VI c00, VI c10, VI c01, VI c11, bool high) {
      VF a = high ? vlerp(high16(c00, true), high16(c10, true), fy) : vlerp(low16(c00, true), low16(c10, true), fy);
      VF e = high ? vlerp(high16(c01, true), high16(c11, true), fy) : vlerp(low16(c01, true), low16(c11, true), fy);
      return vlerp(a, e, fz);
    };
    m[side][0] = yz(lo00, lo10, lo01, lo11, false);
    m[side][1] = yz(lo00, lo10, lo01, lo11, true);
    m[side][2] = yz(hi00, hi10, hi01, hi11, false);
    if (w) m[side][3] = yz(hi00, hi10, hi01, hi11, true);
    if (corners) {
      corners[side] = high16(hi00, true);
      corners[side + 2] = high16(hi10, true);
      corners[side + 4] = high16(hi01, true);
      corners[side + 6] = high16(hi11, true);
    }
    if (labels) {  // the low bits of each corner's x (word 0: x | y << 16)
      const VI mask = VI{} + GradientGridView::kRecordLabelMask;
      labels[side] = lo00 & mask;
      labels[side + 2] = lo10 & mask;
      labels[side + 4] = lo01 & mask;
      labels[side + 6] = lo11 & mask;
    }
  }
  gx = vlerp(m[0][0], m[1][0], fx) * gr.scale;
  gy = vlerp(m[0][1], m[1][1], fx) * gr.scale;
  gz = vlerp(m[0][2], m[1][2], fx) * gr.scale;
  if (w) *w = vlerp(m[0][3], m[1][3], fx);
}

// The compact gradients (big volumes: sampler.hpp CompactGradientView) of each lane's cell: the
// 8 corners' 32-bit records, one gather each, decoded and interpolated by the scalar march's
// trilinearCompactLane.
inline void interpolateCompact(const CompactGradientView& cg, VI base, int oy, int oz, VF fx, VF fy, VF fz, VF& gx,
                               VF& gy, VF& gz) {
  VI w[8];
  for (int i = 0; i < 8; ++i) w[i] = gatherWords(cg.data, base + ((i & 1) ? 1 : 0) + ((i & 2) ? oy : 0) + ((i & 4) ? oz : 0));
  trilinearCompactLane<VecLane>(w, fx, fy, fz, gx, gy, gz);
}

// Prefetch the four record lines of each lane's sample at ray parameter tn. Only for big record
// grids: on the shared CT and Colin27 (57 MB of records) the frames were 3-5 % faster without
// it, on the CT resampled to 384^3 (453 MB) 2-4 % slower (AVX2 and AVX-512, 2 interleaved
// rounds of two copies each).
constexpr double kPrefetchRecordBytes = 256.0 * 1024 * 1024;
inline void prefetchRecords(const GradientGridView& gr, VF ox, VF oy_, VF oz_, VF dx, VF dy, VF dz, VF tn, int nx, int ny,
                            int nz) {
  const int oy = nx, oz = nx * ny;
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

// The packet march for one (voxel type, value source, classifier) variant. The per-sample math
// is lanes.hpp's, on VecLane; what is here is the lane bookkeeping (refill, three-level skipping)
// and the loads (gathers, and the 16-byte record / table loads).
//
// The pixels are those of tiles [tile0, tile1), or for Lens those of `list`. LensRay puts the pixels whose ray
// needs per-sample lens work in `deferred` (Lens renders them after).
template <class T, PacketValue kValue, PacketClass kClass>
__attribute__((flatten, noinline)) void tilesPacket(const TileJob& job, int tile0, int tile1, TileStats& st,
                                                    const std::vector<int>* list = nullptr,
                                                    std::vector<int>* deferred = nullptr) {
  constexpr bool kSlots = kClass == PacketClass::Lens, kLens = kSlots || kClass == PacketClass::LensRay;
  constexpr bool kPreint = kClass == PacketClass::Preint;
  const FrameParams& f = job.frame;
  const T* data = static_cast<const T*>(job.volume.data);
  const int nx = job.volume.nx, ny = job.volume.ny, nz = job.volume.nz;
  const int oy = nx, oz = nx * ny;
  const float slope = job.volume.slope, intercept = job.volume.intercept;
  const GradientGridView& gr = job.gradients;
  const TfTableView& tf = job.classifier.table;
  const float tfScale = kPreint ? tf.preintScale() : tf.scale();
  const auto* table = reinterpret_cast<const std::int16_t*>(
      kLens ? job.lensHalf : (kPreint ? job.preintHalf : job.tfHalf));  // 4 x binary16 per entry
  const bool skip = f.skipping && job.grid.valid();
  const bool prefetch = double(nx) * double(ny) * double(nz) * 8.0 >= kPrefetchRecordBytes;

  // Lane state: the ray (origin, direction, its inverse, first sample t0, last sample kEnd), its
  // current sample k and accumulated colour. A lane with k > kEnd, or terminated early (done),
  // takes the next pixel.
  VF ox{}, oy_{}, oz_{}, dx{}, dy{}, dz{}, idx_{}, idy{}, idz{}, t0{};
  RgbaL<VF> acc{VF{}, VF{}, VF{}, VF{}};
  VI k{}, kEnd = splati(-1);
  // Pre-integration: each lane's previous sample (value, t).
  VF prevV{}, prevT = splat(-3.0e38f);
  // Lenses: per lane, the entry offset of the table under its slots (the context's, or that of
  // the last full-weight lens without a depth range over the ray: a lens is a view cone, so such
  // a lens decides the table of every sample of the ray, and is taken out of the per-sample
  // work); per lane and slot (a lens above it that covers the ray, LensClassifier::PerRay), the
  // table's entry offset, weight and slab; `slots`, the most slots a lane of the packet has; and
  // the union of the contributing tables' skip bits (bit 3t: table t, 0 = context;
  // lens_tables.hpp's fine words). Plain frames: the context's bit only.
  VI baseOff{}, tabOff[kMaxLenses] = {}, skipMask = splati(1);
  // Where a lane's empty-cube radius sits in its flags (skip_grid.hpp, kFineRadiusShift) and a
  // mask for it: lens rays read the radius of the one table they use, none when they use several.
  VI radShift = splati(kFineRadiusShift), radMask = splati(kFineRadiusMax);
  int laneSlots[kLanes] = {}, slots = 0;
  VF lw[kMaxLenses] = {}, lt0[kMaxLenses], lt1[kMaxLenses];
  for (int s = 0; s < kMaxLenses; ++s) {
    lt0[s] = splat(3.0e38f);
    lt1[s] = splat(-3.0e38f);
  }
  int pxX[kLanes], pxY[kLanes];
  bool hasRay[kLanes] = {};
  VI skippedLanes{};  // per lane, summed at the end
  const SkipGridView& grid = job.grid;
  const float F = float(grid.fineSize), B = float(grid.brickSize), C = float(grid.coarseSize);
  std::uint64_t samples = 0, shaded = 0;
  unsigned live = (1u << kLanes) - 1u, done = 0;  // done: terminated early
  auto makeStream = [&]() {
    if constexpr (kSlots) return ListStream{job, *list};
    else return PixelStream(job, tile0, tile1);
  };
  auto pixels = makeStream();
  RayQueue queue;
  std::uint64_t handedOn = 0;  // pixels put in `deferred`

  auto writePixel = [&](int l) {
    Rgbaf c = overBackground(Rgbaf{acc.r[l], acc.g[l], acc.b[l], acc.a[l]}, f.background);
    job.out[std::size_t(pxY[l]) * std::size_t(f.renderWidth) + std::size_t(pxX[l])] =
        Rgba8{unitToByte(c.r), unitToByte(c.g), unitToByte(c.b), unitToByte(c.a)};
  };
  // The lens slots of lane l's new ray (the scalar classifier's forRay, once per ray). False
  // where LensRay hands the ray on (it needs slots) and the lane stays as it was.
  auto setLenses = [&](int l, int q) {
    RayContext rc;
    rc.px = queue.pxf[q];
    rc.py = queue.pyf[q];
    rc.dirWorld = Vec3f{queue.wx[q], queue.wy[q], queue.wz[q]};
    const LensClassifier::PerRay p = job.lens.forRay(rc);
    int mask = p.contextContributes ? 1 : 0, first = 0;
    baseOff[l] = 0;
    for (int s = 0; s < p.n; ++s) {
      if (p.insideContributes[s]) mask |= 1 << (3 * (p.idx[s] + 1));
      if (p.w[s] >= 1.f && p.t0[s] <= -3.0e38f && p.t1[s] >= 3.0e38f) {  // (forRay's whole-ray slab)
        baseOff[l] = (p.idx[s] + 1) * tf.size;
        first = s + 1;
      }
    }
    const int n = p.n - first;
    if constexpr (!kSlots) {
      if (n > 0) return false;  // (the Lens pass marches it)
    } else {
      for (int s = 0; s < kMaxLenses; ++s) {
        if (s < n) {
          tabOff[s][l] = (p.idx[first + s] + 1) * tf.size;
          lw[s][l] = p.w[first + s];
          lt0[s][l] = p.t0[first + s];
          lt1[s][l] = p.t1[first + s];
        } else {
          tabOff[s][l] = 0;
          lw[s][l] = 0.f;
          lt0[s][l] = 3.0e38f;
          lt1[s][l] = -3.0e38f;
        }
      }
      laneSlots[l] = n;
    }
    skipMask[l] = mask;
    const bool oneTable = mask != 0 && (mask & (mask - 1)) == 0;
    radShift[l] = kWordRadiusShift + (oneTable ? __builtin_ctz(unsigned(mask)) : 0);
    radMask[l] = oneTable ? kFineRadiusMax : 0;
    return true;
  };
  // Finishes lane l's ray and starts the next pixel's (the same ray and span as renderPixel).
  auto refill = [&](int l) {
    if (hasRay[l]) writePixel(l);
    done &= ~(1u << l);
    hasRay[l] = false;
    acc.r[l] = acc.g[l] = acc.b[l] = acc.a[l] = 0.f;
    k[l] = 0;
    kEnd[l] = -1;
    prevT[l] = -3.0e38f;
    while (queue.next < queue.n || queue.fill(f, pixels, job.out)) {
      const int q = queue.next++;
      if constexpr (kLens) {
        if (!setLenses(l, q)) {
          deferred->push_back(queue.py[q] * f.renderWidth + queue.px[q]);
          ++handedOn;
          continue;
        }
      }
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
    if (kSlots && need) {  // (the refilled lanes may need more or fewer slots)
      while (need) {
        int l = __builtin_ctz(need);
        need &= need - 1u;
        refill(l);
      }
      slots = 0;
      for (int q = 0; q < kLanes; ++q) slots = laneSlots[q] > slots ? laneSlots[q] : slots;
    }
    while (need) {
      int l = __builtin_ctz(need);
      need &= need - 1u;
      refill(l);
    }
    if (!live) break;
    // Empty-space skipping, all lanes at once (the scalar march's nextSegment, vectorised, over
    // three levels): one gather of the flags of the sample's fine block says whether the fine
    // block, its brick and its coarse block are empty for the tables the lane's ray uses; a
    // lane in an empty fine block jumps to the exit of the largest empty block around it
    // instead of sampling this round. The bricks' ranges have a 1-voxel border and the fine
    // blocks' cover exactly the voxels their points interpolate from (render/common/brick_grid.hpp),
    // so the jumped samples have zero opacity. Pre-integrated frames jump over
    // empty bricks and coarse blocks as the scalar march does (a sample's segment starts at the
    // previous sample, so both must take the same samples there) and over fine blocks whose
    // neighbourhood is empty (an empty cube of radius r >= 1, skip_grid.hpp: the segments into,
    // inside and out of the block are transparent, in the scalar march too; the sample after the
    // jump, whose front is then its own value, gets zero opacity either way), and past the cube
    // of radius r - 1 around them, whose blocks all have such a neighbourhood. In another empty
    // fine block they take the block's first sample (its segment comes from outside) and its
    // last (its value is the next segment's front) and leave out those between, whose segments
    // lie inside the block's empty range.
    VI act = k <= kEnd;
    const VF t = t0 + toF(k) * f.stepMm;
    const VF rx = ox + dx * t, ry = oy_ + dy * t, rz = oz_ + dz * t;
    VI flags{};  // the fine blocks' skip (and label) bits, when skipping
    VI kNext = k + 1;  // each lane's sample after this one (pre-integrated frames may leave some out)
    if (skip) {
      // (Bounded so the block indices fit an int even for a degenerate ray: an out-of-range
      // float-to-int conversion gives INT_MIN, which the clamps below would not catch.)
      const VF px = vclamp0(rx, 1.0e9f), py = vclamp0(ry, 1.0e9f), pz = vclamp0(rz, 1.0e9f);
      const VI fi = vmini(toI(px * grid.invFineSize), splati(grid.fbx - 1));
      const VI fj = vmini(toI(py * grid.invFineSize), splati(grid.fby - 1));
      const VI fk = vmini(toI(pz * grid.invFineSize), splati(grid.fbz - 1));
      const VI fine = (fk * grid.fby + fj) * grid.fbx + fi;
      flags = kLens ? gatherWords(job.lensFineWords, fine) : gatherBytes(grid.fineFlags, fine);
      const VI brickEmpty = (flags & (skipMask << 1)) == 0, coarseEmpty = (flags & (skipMask << 2)) == 0;
      // The radius of the empty cube around the fine block (skip_grid.hpp; 0 without one).
      const VI r0 = (flags >> radShift) & radMask;
      const VI empty = act & (kPreint ? brickEmpty | (r0 > 0) : (flags & skipMask) == 0);
      // The first sample past the box [l, l + g) per axis that holds the sample (exitDistance();
      // at least the next sample, at most past the ray's end); firstPast: past the block of
      // size g around the sample.
      auto firstPastBox = [&](VF lx, VF ly, VF lz, VF g) {
        const VF tx = idx_ > 0.f ? (lx + g - ox) * idx_ : (idx_ < 0.f ? (lx - ox) * idx_ : 3.0e38f);
        const VF ty = idy > 0.f ? (ly + g - oy_) * idy : (idy < 0.f ? (ly - oy_) * idy : 3.0e38f);
        const VF tz = idz > 0.f ? (lz + g - oz_) * idz : (idz < 0.f ? (lz - oz_) * idz : 3.0e38f);
        const VF tb = vmin(tx, vmin(ty, tz));
        const VI kn = toI(vceil(vmin((tb - t0) / f.stepMm, splat(2.0e9f))));
        return vmini(vmaxi(kn, k + 1), kEnd + 1);
      };
      auto firstPast = [&](VF g, VF ig) {
        return firstPastBox(toF(toI(px * ig)) * g, toF(toI(py * ig)) * g, toF(toI(pz * ig)) * g, g);
      };
      if (laneBits(empty)) {
        const VF g = coarseEmpty ? splat(C) : (brickEmpty ? splat(B) : splat(F));
        const VF ig = coarseEmpty ? splat(grid.invCoarseSize) : (brickEmpty ? splat(grid.invBrickSize) : splat(grid.invFineSize));
        VI kn = firstPast(g, ig);
        // Past the cube of empty fine blocks around the lane's block (radius r; r = 0 gives the
        // block itself), where that reaches further: both boxes are empty and hold the sample.
        // (Pre-integrated frames: the cube of radius r - 1, whose blocks' neighbourhoods are empty.)
        const VI r = kPreint ? (r0 > 0 ? r0 - 1 : r0) : r0;
        if (laneBits(empty & (r > 0))) {
          const VF lo = toF(splati(0) - r) * F, size = toF(2 * r + 1) * F;
          kn = vmaxi(kn, firstPastBox(toF(fi) * F + lo, toF(fj) * F + lo, toF(fk) * F + lo, size));
        }
        skippedLanes += empty ? kn - k : 0;
        k = empty ? kn : k;
        act &= ~empty;
        if (!laneBits(act)) continue;  // every lane jumped: no sampling this round
      }
      if constexpr (kPreint) {
        const VI fineEmpty = act & ((flags & skipMask) == 0);
        if (laneBits(fineEmpty)) {
          const VI last = firstPast(splat(F), splat(grid.invFineSize)) - 1;  // the block's last sample
          const VI jump = fineEmpty & (last > k + 1);
          skippedLanes += jump ? last - k - 1 : 0;
          kNext = jump ? last : kNext;
        }
      }
    }
    const unsigned actBits = laneBits(act);
    samples += std::uint64_t(__builtin_popcount(actBits));

    VI i, j, kk;
    VF fx, fy, fz;
    cellLane<VecLane>(rx, ry, rz, nx, ny, nz, i, j, kk, fx, fy, fz);
    const VI base = (kk * ny + j) * nx + i;

    VF value, gx{}, gy{}, gz{};
    bool haveGradient = false;
    if constexpr (kValue == PacketValue::Records) {
      if (prefetch) prefetchRecords(gr, ox, oy_, oz_, dx, dy, dz, t + f.stepMm, nx, ny, nz);
      VF w;
      interpolateRecords(gr, base, oy, oz, fx, fy, fz, gx, gy, gz, &w);
      value = (w + gr.valueOffset) * slope + intercept;
      haveGradient = true;
    } else if constexpr (kValue == PacketValue::Labeled) {
      // Where every active lane's fine block has one label (kFineOneLabel: inside a tissue or the
      // background), the label-aware value is the trilinear one: no per-corner label work. (Only
      // with skipping on: the bits come with the skip flags.)
      const VI oneLabel = (flags & (kLens ? VI{} + int(kWordOneLabel) : VI{} + int(kFineOneLabel))) != 0;
      const bool one = skip && VecLane::all(oneLabel | ~act);
      VF v[8];
      if (f.shading && gr.hasValue) {
        // Shaded: the records hold each corner's value beside its gradient, so one set of
        // loads gives both (the volume's own corners would be a second set of gathers).
        if (prefetch) prefetchRecords(gr, ox, oy_, oz_, dx, dy, dz, t + f.stepMm, nx, ny, nz);
        VF w;
        VI lab[8];
        const bool recordLabels = !one && gr.labelBits;
        interpolateRecords(gr, base, oy, oz, fx, fy, fz, gx, gy, gz, &w, one ? nullptr : v, recordLabels ? lab : nullptr);
        haveGradient = true;
        if (one) {
          value = (w + gr.valueOffset) * slope + intercept;
        } else {
          for (auto& c : v) c = (c + gr.valueOffset) * slope + intercept;
          // (With labelBits the records carry each corner's label: no test against the bands.)
          value = recordLabels ? labeledValueLane<VecLane>(job.labels.count, lab, v, fx, fy, fz)
                               : labeledValueLane<VecLane>(job.labels, v, fx, fy, fz);
        }
      } else {
        gatherCorners(data, base, oy, oz, v);
        if (one) {
          value = trilinearLane(v, fx, fy, fz) * slope + intercept;
        } else {
          for (auto& c : v) c = c * slope + intercept;
          value = labeledValueLane<VecLane>(job.labels, v, fx, fy, fz);
        }
      }
    } else {
      VF v[8];
      gatherCorners(data, base, oy, oz, v);
      value = trilinearLane(v, fx, fy, fz) * slope + intercept;
    }

    // Classification from the binary16 copies of the tables: one 8-byte entry per lookup.
    RgbaL<VF> c;
    if constexpr (kPreint) {
      const VF front = preintFront(value, t, prevV, prevT, f.stepMm);
      prevV = act ? value : prevV;
      prevT = act ? t : prevT;
      c = lookupPreintLane<VecLane>(HalfFetch{table, VI{}}, front, value, tf.lo, tfScale, tf.preintSize);
    } else {
      if constexpr (kLens) {
        auto lookup = [&](VI off) { return lookupLane<VecLane>(HalfFetch{table, off}, value, tf.lo, tfScale, tf.size); };
        if constexpr (kSlots) c = classifyLensesLane<VecLane>(lookup, slots, baseOff, tabOff, lw, lt0, lt1, t, act);
        else c = lookup(baseOff);  // (classifyLensesLane with no slot above the base)
      } else {
        c = lookupLane<VecLane>(HalfFetch{table, VI{}}, value, tf.lo, tfScale, tf.size);
      }
    }
    const VI vis = act & (c.a > 0.f);
    const unsigned visBits = laneBits(vis);
    if (!visBits) { k = act ? kNext : k; continue; }
    c.a = vis ? c.a : 0.f;
    if (f.shading) {
      shaded += std::uint64_t(__builtin_popcount(visBits));
      if (!haveGradient) {
        if (job.compactGradients.data) {
          interpolateCompact(job.compactGradients, base, oy, oz, fx, fy, fz, gx, gy, gz);
        } else if (gr.data) {
          interpolateRecords(gr, base, oy, oz, fx, fy, fz, gx, gy, gz, nullptr);
        } else {
          // No gradient grid (a big volume within its memory budget, or before its grid is
          // built): TrilinearSampler's gradient, from the cell's corners and 24 more voxels.
          VF c[8], ux, uy, uz;
          gatherCorners(data, base, oy, oz, c);
          fieldGradientLane<VecLane>(VoxelFetch<T>{data, nx, ny}, i, j, kk, fx, fy, fz, nx, ny, nz, c, ux, uy, uz);
          const Mat3f& m = job.modelGradFromVoxelGrad;
          const float s = 0.5f * slope;
          gx = (m.m[0][0] * ux + m.m[0][1] * uy + m.m[0][2] * uz) * s;
          gy = (m.m[1][0] * ux + m.m[1][1] * uy + m.m[1][2] * uz) * s;
          gz = (m.m[2][0] * ux + m.m[2][1] * uy + m.m[2][2] * uz) * s;
        }
      }
      shadePhongLane<VecLane>(f, c, gx, gy, gz);
    }
    compositeLane(acc, c);
    done |= laneBits(act & (acc.a >= f.earlyTermination));
    k = act ? kNext : k;
  }
  st.samples += samples;
  for (int l = 0; l < kLanes; ++l) st.skipped += std::uint64_t(skippedLanes[l]);
  st.shaded += shaded;
  st.rays += pixels.pixels - handedOn;
}

// The variant for this job (packetsApply(job) must hold).
template <class T>
inline void tilesPacketFor(const TileJob& job, int tile0, int tile1, TileStats& st) {
  if constexpr (std::is_same_v<T, std::uint8_t> || std::is_same_v<T, std::int16_t> || std::is_same_v<T, std::uint16_t> ||
                std::is_same_v<T, float>) {
    // (Pre-integrated frames from the 2-byte volume, with the records for the visible samples'
    // gradient only, measured no faster, so every shaded frame of an integer volume of at most
    // 16 bits reads the records.)
    const bool records = job.frame.shading && job.gradients.hasValue;
    // Lens frames: the rays whose table the lenses decide per ray first, then those that need
    // per-sample lens work (usually a lens's soft border) from the list the first pass made.
    auto lenses = [&](auto value) {
      constexpr PacketValue kV = decltype(value)::value;
      std::vector<int> deferred;
      tilesPacket<T, kV, PacketClass::LensRay>(job, tile0, tile1, st, nullptr, &deferred);
      if (!deferred.empty()) tilesPacket<T, kV, PacketClass::Lens>(job, 0, 0, st, &deferred);
    };
    if (job.labelAware) {
      if (job.useLens) lenses(std::integral_constant<PacketValue, PacketValue::Labeled>{});
      else tilesPacket<T, PacketValue::Labeled, PacketClass::Tf>(job, tile0, tile1, st);
      return;
    }
    const PacketClass cls = job.useLens ? PacketClass::Lens : (job.classifier.preintegrated ? PacketClass::Preint : PacketClass::Tf);
    auto run = [&](auto value) {
      constexpr PacketValue kV = decltype(value)::value;
      switch (cls) {
        case PacketClass::Tf: tilesPacket<T, kV, PacketClass::Tf>(job, tile0, tile1, st); break;
        case PacketClass::Preint: tilesPacket<T, kV, PacketClass::Preint>(job, tile0, tile1, st); break;
        case PacketClass::LensRay:
        case PacketClass::Lens: lenses(value); break;
      }
    };
    if constexpr (!std::is_same_v<T, float>) {
      if (records) {
        run(std::integral_constant<PacketValue, PacketValue::Records>{});
        return;
      }
    }
    run(std::integral_constant<PacketValue, PacketValue::Volume>{});
  }
}

}  // namespace
}  // namespace ll::render::detail
#endif  // __AVX2__
