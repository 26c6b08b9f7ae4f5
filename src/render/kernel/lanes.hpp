#pragma once
// The per-sample math of the march, written once over a lane policy L, so the scalar march
// (march.hpp, also the CUDA kernel's) and the CPU's ray packets (render/cpu/packet_march.hpp:
// 8 or 16 rays in AVX2 / AVX-512 lanes) instantiate the same code: a change to the trilinear
// rule, the label-aware rule, the table lookups, the lens mix, Phong or Eq. 3 is one edit.
//
// A lane policy names its types and the few operations that differ between a float and a
// vector (everything else is plain arithmetic, and `m ? a : b` selects per lane on GCC vector
// types as it does on floats):
//   using F = ...;                 one float per lane (float, or a GCC vector of floats)
//   using I = ...;                 one int per lane
//   static F splat(float); static I splati(int);
//   static F toF(I); static I toI(F);       (truncation, as int(float))
//   static F sqrt(F); static F abs(F);
//   static F pow(F x, float p);              kpow per lane
//   static bool all(M m), any(M m);          every / some lane's mask set (a branch for the packet)
// Comparisons give a bool (scalar) or an integer mask vector (lanes); both select with `?:`.
//
// Loads stay outside: the functions here take the 8 corner values, the table entries etc. that
// the caller's fetch policy (pointer loads, or gathers) brought in.
#include <cmath>

#include "core/hd.hpp"
#include "render/kernel/frame.hpp"
#include "render/kernel/kmath.hpp"
#include "render/kernel/scalar_lane.hpp"

namespace ll::render {

// A straight (not premultiplied) colour per lane.
template <class F>
struct RgbaL {
  F r, g, b, a;
};

// clamp to [0, hi] written as max then min (a NaN goes to 0), as kclamp / TfTableView::clampIndex.
template <class F>
LL_HD_INLINE F clampLane(F v, float hi) {
  v = v > 0.f ? v : 0.f;
  return v < hi ? v : hi;
}

template <class F>
LL_HD_INLINE F lerpLane(F a, F b, F t) {
  return a + (b - a) * t;
}

// The cell of a sample (GridShape::cell): clamp to the grid, floor, fractions. i stays <= n - 2
// (and 0 on a one-voxel axis) so the +1 neighbour exists.
template <class L>
LL_HD_INLINE void cellLane(typename L::F x, typename L::F y, typename L::F z, int nx, int ny, int nz, typename L::I& i,
                           typename L::I& j, typename L::I& k, typename L::F& fx, typename L::F& fy, typename L::F& fz) {
  using F = typename L::F;
  using I = typename L::I;
  const F cx = clampLane(x, float(nx - 1)), cy = clampLane(y, float(ny - 1)), cz = clampLane(z, float(nz - 1));
  const I ti = L::toI(cx), tj = L::toI(cy), tk = L::toI(cz);
  const I mi = L::splati(kmaxi(nx - 2, 0)), mj = L::splati(kmaxi(ny - 2, 0)), mk = L::splati(kmaxi(nz - 2, 0));
  i = ti < mi ? ti : mi;
  j = tj < mj ? tj : mj;
  k = tk < mk ? tk : mk;
  fx = cx - L::toF(i);
  fy = cy - L::toF(j);
  fz = cz - L::toF(k);
}

// Trilinear interpolation of the cell's 8 corners v[i], i = x + 2y + 4z: x first, then y, z.
template <class F>
LL_HD_INLINE F trilinearLane(const F v[8], F fx, F fy, F fz) {
  const F a = lerpLane(v[0], v[1], fx), b = lerpLane(v[2], v[3], fx);
  const F e = lerpLane(v[4], v[5], fx), g = lerpLane(v[6], v[7], fx);
  return lerpLane(lerpLane(a, b, fy), lerpLane(e, g, fy), fz);
}

// The gradient of the trilinear field at a sample, as TrilinearSampler defines it (the field one
// voxel either side on each axis, differenced: twice the central difference, in stored units
// per voxel), written as the trilinear mix of the differences at the cell's 8 voxels. That is
// the same value (the field is linear between voxels, and the clamp at the grid's faces lands
// on the same voxels) from 24 voxels besides the cell's 8 corners v (i = x + 2y + 4z) instead
// of 6 trilinear samples' 48. fetch.one(x, y, z): the stored voxel per lane; fetch.pair(x, y,
// z, a, b): the voxels at x and x + 1 (x <= nx - 2, or x = 0 = nx - 1 with a = b), which lie
// side by side; (i, j, k), (fx, fy, fz): the cell (cellLane).
template <class L, class Fetch>
LL_HD_INLINE void fieldGradientLane(const Fetch& fetch, typename L::I i, typename L::I j, typename L::I k, typename L::F fx,
                                    typename L::F fy, typename L::F fz, int nx, int ny, int nz,
                                    const typename L::F v[8], typename L::F& gx, typename L::F& gy,
                                    typename L::F& gz) {
  using F = typename L::F;
  using I = typename L::I;
  auto low = [](I a) {
    const I z = L::splati(0);
    return a < z ? z : a;
  };
  auto high = [](I a, int n) {
    const I m = L::splati(n - 1);
    return a > m ? m : a;
  };
  // Per axis: the voxel before the cell, the cell's two, the one after (clamped to the grid).
  const I xs[4] = {low(i - 1), i, high(i + 1, nx), high(i + 2, nx)};
  const I ys[4] = {low(j - 1), j, high(j + 1, ny), high(j + 2, ny)};
  const I zs[4] = {low(k - 1), k, high(k + 1, nz), high(k + 2, nz)};
  // The y and z neighbours of the cell's x = i and x = i + 1 voxels, as pairs.
  F ym[2][2], yp[2][2], zm[2][2], zp[2][2];  // [c][x side]
  for (int c = 0; c < 2; ++c) {
    fetch.pair(i, ys[0], zs[1 + c], ym[c][0], ym[c][1]);
    fetch.pair(i, ys[3], zs[1 + c], yp[c][0], yp[c][1]);
    fetch.pair(i, ys[1 + c], zs[0], zm[c][0], zm[c][1]);
    fetch.pair(i, ys[1 + c], zs[3], zp[c][0], zp[c][1]);
  }
  F ex[2][2], ey[2][2], ez[2][2];  // per corner pair of the other two axes: along the axis's fraction
  for (int b = 0; b < 2; ++b)
    for (int c = 0; c < 2; ++c) {
      ex[b][c] = lerpLane(v[1 + 2 * b + 4 * c] - fetch.one(xs[0], ys[1 + b], zs[1 + c]),
                          fetch.one(xs[3], ys[1 + b], zs[1 + c]) - v[2 * b + 4 * c], fx);
      ey[b][c] = lerpLane(v[b + 2 + 4 * c] - ym[c][b], yp[c][b] - v[b + 4 * c], fy);
      ez[b][c] = lerpLane(v[b + 2 * c + 4] - zm[c][b], zp[c][b] - v[b + 2 * c], fz);
    }
  gx = lerpLane(lerpLane(ex[0][0], ex[1][0], fy), lerpLane(ex[0][1], ex[1][1], fy), fz);
  gy = lerpLane(lerpLane(ey[0][0], ey[1][0], fx), lerpLane(ey[0][1], ey[1][1], fx), fz);
  gz = lerpLane(lerpLane(ez[0][0], ez[1][0], fx), lerpLane(ez[0][1], ez[1][1], fx), fy);
}

// Label intervals (real values): label j + 1 is [lo[j], hi[j]]; the first match wins.
struct LabelBandsView {
  static constexpr int kMax = 8;
  float lo[kMax]{}, hi[kMax]{};
  int count = 0;
  LL_HD_INLINE int labelOf(float v) const {
    for (int j = 0; j < count; ++j)
      if (v >= lo[j] && v <= hi[j]) return j + 1;
    return 0;
  }
  LL_HD_INLINE bool sameAs(const LabelBandsView& o) const {
    if (count != o.count) return false;
    for (int j = 0; j < kMax; ++j)
      if (lo[j] != o.lo[j] || hi[j] != o.hi[j]) return false;
    return true;
  }
};

// Each corner's label from the bands (LabelBandsView::labelOf per lane, with selects).
template <class L>
LL_HD_INLINE void cornerLabelsLane(const LabelBandsView& bands, const typename L::F v[8], typename L::I lab[8]) {
  const int nb = bands.count < LabelBandsView::kMax ? bands.count : LabelBandsView::kMax;
  for (int i = 0; i < 8; ++i) {
    typename L::I l = L::splati(0);
    for (int j = nb - 1; j >= 0; --j)  // backwards, so the first matching band is the last write
      l = (v[i] >= bands.lo[j] && v[i] <= bands.hi[j]) ? L::splati(j + 1) : l;
    lab[i] = l;
  }
}

// The label-aware value (labeled_sampler.hpp explains the rule) from the cell's 8 real corner
// values v[i] (i = x + 2y + 4z), their labels lab[i] (0 ... labelCount) and the fractions: the
// label with the largest total trilinear weight wins (the nearest corner's label on a tie), the
// value is the trilinear mix of the winner's corners, renormalised. Per lane with selects: labels
// are per-lane integers, the per-label weights a short loop over the labels.
template <class L>
LL_HD_INLINE typename L::F labeledValueLane(int labelCount, const typename L::I lab[8], const typename L::F v[8],
                                            typename L::F fx, typename L::F fy, typename L::F fz) {
  using F = typename L::F;
  using I = typename L::I;
  const F gx[2] = {1.f - fx, fx}, gy[2] = {1.f - fy, fy}, gz[2] = {1.f - fz, fz};
  F wv[8], all = L::splat(0.f);
  const int nb = labelCount < LabelBandsView::kMax ? labelCount : LabelBandsView::kMax;
  F w[8];
  for (int i = 0; i < 8; ++i) {
    w[i] = gx[i & 1] * gy[(i >> 1) & 1] * gz[(i >> 2) & 1];
    wv[i] = w[i] * v[i];
    all += wv[i];
  }
  // Inside one tissue (most samples) every corner has the same label: the winner's weight is 1
  // and the value the plain weighted sum, without the per-label loops.
  auto uniform = lab[1] == lab[0];
  for (int i = 2; i < 8; ++i) uniform = uniform & (lab[i] == lab[0]);
  if (L::all(uniform)) return all;
  // The nearest corner: on each axis the side of the larger weight (the lower side on a tie).
  const auto hx = fx > 0.5f, hy = fy > 0.5f, hz = fz > 0.5f;
  const I x0 = hx ? lab[1] : lab[0], x1 = hx ? lab[3] : lab[2], x2 = hx ? lab[5] : lab[4], x3 = hx ? lab[7] : lab[6];
  const I y0 = hy ? x1 : x0, y1 = hy ? x3 : x2;
  const I labNearest = hz ? y1 : y0;
  // Each label's weight; the winner starts from the nearest corner's label and takes a label only
  // if strictly heavier.
  F lw[LabelBandsView::kMax + 1];
  F lwBest = L::splat(0.f);
  for (int j = 0; j <= nb; ++j) {
    lw[j] = L::splat(0.f);
    for (int i = 0; i < 8; ++i) lw[j] += lab[i] == j ? w[i] : 0.f;
    lwBest = labNearest == j ? lw[j] : lwBest;
  }
  I best = labNearest;
  for (int j = 0; j <= nb; ++j) {
    const auto heavier = lw[j] > lwBest;
    best = heavier ? L::splati(j) : best;
    lwBest = heavier ? lw[j] : lwBest;
  }
  F own = L::splat(0.f);
  for (int i = 0; i < 8; ++i) own += lab[i] == best ? wv[i] : 0.f;
  // One label in the whole cell (a lane of a packet that is not uniform as a whole): the plain
  // weighted sum. Else the winner's weight is at least the nearest corner's (1/8 or more).
  const F safe = lwBest > 0.f ? lwBest : 1.f;
  return lwBest >= 1.f - 1e-6f ? all : own / safe;
}

// The same with the corners' labels from the bands.
template <class L>
LL_HD_INLINE typename L::F labeledValueLane(const LabelBandsView& bands, const typename L::F v[8], typename L::F fx,
                                            typename L::F fy, typename L::F fz) {
  typename L::I lab[8];
  cornerLabelsLane<L>(bands, v, lab);
  return labeledValueLane<L>(bands.count, lab, v, fx, fy, fz);
}

// Index and fraction of a 1-D table lookup (TfTableView::lookupScaled): t = (v - lo) * scale,
// clamped to [0, size - 1]; entry i <= size - 2 so i + 1 exists (t = size - 1 gives f = 1).
template <class L>
LL_HD_INLINE void tableIndexLane(typename L::F v, float lo, float scale, int size, typename L::I& i, typename L::F& f) {
  const typename L::F t = clampLane((v - lo) * scale, float(size - 1));
  const typename L::I ti = L::toI(t), m = L::splati(size - 2);
  i = ti < m ? ti : m;
  f = t - L::toF(i);
}

template <class F>
LL_HD_INLINE RgbaL<F> lerpRgba(const RgbaL<F>& a, const RgbaL<F>& b, F f) {
  return RgbaL<F>{lerpLane(a.r, b.r, f), lerpLane(a.g, b.g, f), lerpLane(a.b, b.b, f), lerpLane(a.a, b.a, f)};
}

// A 1-D table lookup: `fetch.pair(i, a, b)` returns entries i and i + 1 (RgbaL) per lane (one
// call, as they lie side by side: the packets read both with one load per lane).
template <class L, class Fetch>
LL_HD_INLINE RgbaL<typename L::F> lookupLane(const Fetch& fetch, typename L::F v, float lo, float scale, int size) {
  typename L::I i;
  typename L::F f;
  tableIndexLane<L>(v, lo, scale, size, i, f);
  RgbaL<typename L::F> a, b;
  fetch.pair(i, a, b);
  return lerpRgba(a, b, f);
}

// A pre-integrated lookup (TfTableView::lookupPreintScaled): bilinear over (front, back) in the
// n x n table; `fetch.pair(index, a, b)` returns entries front * n + back and the one after.
template <class L, class Fetch>
LL_HD_INLINE RgbaL<typename L::F> lookupPreintLane(const Fetch& fetch, typename L::F front, typename L::F back, float lo,
                                                   float scale, int n) {
  using F = typename L::F;
  using I = typename L::I;
  I i, j;
  F fx, fy;
  tableIndexLane<L>(front, lo, scale, n, i, fx);
  tableIndexLane<L>(back, lo, scale, n, j, fy);
  const I row = i * n + j;
  RgbaL<F> e00, e01, e10, e11;
  fetch.pair(row, e00, e01);
  fetch.pair(row + n, e10, e11);
  const F w00 = (1.f - fx) * (1.f - fy), w01 = (1.f - fx) * fy, w10 = fx * (1.f - fy), w11 = fx * fy;
  return RgbaL<F>{w00 * e00.r + w01 * e01.r + w10 * e10.r + w11 * e11.r, w00 * e00.g + w01 * e01.g + w10 * e10.g + w11 * e11.g,
                  w00 * e00.b + w01 * e01.b + w10 * e10.b + w11 * e11.b, w00 * e00.a + w01 * e01.a + w10 * e10.a + w11 * e11.a};
}

// Pre-integration's front value (TfClassifier): the previous sample's value when it is the
// sample just before (t a step back), else the sample's own (after a skip, or the first).
template <class F>
LL_HD_INLINE F preintFront(F v, F t, F prevV, F prevT, float stepMm) {
  return t - prevT < 1.5f * stepMm ? prevV : v;
}

// Mix of two straight samples with weight w for b (the lens): opacities lerp, colours are
// opacity-weighted, so a transparent side does not tint the other.
template <class L>
LL_HD_INLINE RgbaL<typename L::F> mixSamplesLane(const RgbaL<typename L::F>& a, const RgbaL<typename L::F>& b,
                                                 typename L::F w) {
  using F = typename L::F;
  const F wa = (1.f - w) * a.a, wb = w * b.a;
  const F al = wa + wb;
  const auto pos = al > 0.f;
  const F inv = 1.f / (pos ? al : L::splat(1.f));
  return RgbaL<F>{pos ? (wa * a.r + wb * b.r) * inv : lerpLane(a.r, b.r, w),
                  pos ? (wa * a.g + wb * b.g) * inv : lerpLane(a.g, b.g, w),
                  pos ? (wa * a.b + wb * b.b) * inv : lerpLane(a.b, b.b, w), pos ? al : L::splat(0.f)};
}

// The lenses over the context (LensClassifier::PerRay::classify), for n lens slots of a ray:
// slot s covers the samples with t in [t0[s], t1[s]] with weight w[s] and reads table tab[s]
// (0 is the context's); `lookup(tab)` classifies the sample by that table per lane. Later
// lenses lie on top, c = mix(c, lens, w) (mixSamplesLane): a lens of weight 1 replaces what came before it,
// so one lookup, at the per-lane table of the last such lens the sample is in (the context
// where none), stands for everything below it, and only the later lenses of weight < 1 (a soft
// border) look up their own table and mix. `act`: the lanes that need a result. `base`: the
// table under slot 0 (the context's 0, or that of a full-weight lens without a depth range that
// covers the whole ray, which a caller may take out of the slots: it hides every slot before it,
// so the result is the same and a ray inside one hard lens takes no per-slot work).
template <class L, class Lookup, class M>
LL_HD_INLINE RgbaL<typename L::F> classifyLensesLane(const Lookup& lookup, int n, typename L::I base, const typename L::I* tab,
                                                     const typename L::F* w, const typename L::F* t0,
                                                     const typename L::F* t1, typename L::F t, M act) {
  using F = typename L::F;
  using I = typename L::I;
  I top = base, lastFull = L::splati(-1);
  bool anyIn = false;
  for (int s = 0; s < n; ++s) {
    const M in = act & !(t < t0[s] || t > t1[s]);
    anyIn = anyIn || L::any(in);
    const M full = in & (w[s] >= 1.f);
    top = full ? tab[s] : top;
    lastFull = full ? L::splati(s) : lastFull;
  }
  RgbaL<F> c = lookup(top);
  if (!anyIn) return c;
  for (int s = 0; s < n; ++s) {
    const M part = act & !(t < t0[s] || t > t1[s]) & (w[s] < 1.f) & (lastFull < s);
    if (!L::any(part)) continue;
    const RgbaL<F> m = mixSamplesLane<L>(c, lookup(tab[s]), w[s]);
    c = RgbaL<F>{part ? m.r : c.r, part ? m.g : c.g, part ? m.b : c.b, part ? m.a : c.a};
  }
  return c;
}

// Phong with a headlight (shading.hpp says why each term), on the TF colour c with the
// model-frame gradient (gx, gy, gz). A zero gradient gives the unlit colour: w = 0, so
// diffuse = ambient + diffuse and no specular.
template <class L>
LL_HD_INLINE void shadePhongLane(const FrameParams& f, RgbaL<typename L::F>& c, typename L::F gx, typename L::F gy,
                                 typename L::F gz) {
  using F = typename L::F;
  const F len = L::sqrt(gx * gx + gy * gy + gz * gz);
  const auto lit = len > 0.f;
  const F safeLen = lit ? len : L::splat(1.f);
  F w = L::splat(1.f);
  if (f.gradientRefInv > 0.f) {
    const F r = len * f.gradientRefInv;
    w = r < 1.f ? r : L::splat(1.f);
  }
  w = lit ? w : L::splat(0.f);
  const F nl = lit ? L::abs(gx * f.lightModel.x + gy * f.lightModel.y + gz * f.lightModel.z) / safeLen : L::splat(0.f);
  const F diffuse = f.phong.ambient + f.phong.diffuse * (w * nl + (1.f - w));
  const F spec = w * f.phong.specular * L::pow(nl, f.phong.power);
  const F r = c.r * diffuse + spec, g = c.g * diffuse + spec, b = c.b * diffuse + spec;
  c.r = r < 1.f ? r : L::splat(1.f);
  c.g = g < 1.f ? g : L::splat(1.f);
  c.b = b < 1.f ? b : L::splat(1.f);
}

// Front-to-back compositing, Eq. 3: c* += (1 - a*) a c ; a* += (1 - a*) a (s.a is the opacity
// of ONE step, already corrected for the step length).
template <class F>
LL_HD_INLINE void compositeLane(RgbaL<F>& acc, const RgbaL<F>& s) {
  const F w = (1.f - acc.a) * s.a;
  acc.r += w * s.r;
  acc.g += w * s.g;
  acc.b += w * s.b;
  acc.a += w;
}

}  // namespace ll::render
