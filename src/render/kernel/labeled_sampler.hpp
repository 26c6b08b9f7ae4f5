#pragma once
// Label-aware sampling for layered volumes (DESIGN.md "MRI bands"): a Sampler policy for
// marchRay (see sampler.hpp for the contract).
//
// Why: in a layered MRI each tissue's intensities live in their own band (CSF [1, 1892],
// GM [1900, 3013], WM [3020, 4095], background 0). Trilinear interpolation between a CSF voxel
// and a WM voxel passes through GM's band, and between WM and the background through GM's and
// CSF's: the plain sampler paints a false GM shell around every CSF|WM and WM|background border.
//
// How: each of the 8 voxels of the sample's cell gets a label, the band its value lies in
// (label j + 1 for band j's interval, 0 for a value in no band: background or a gap); the label
// with the largest total trilinear weight wins (the nearest voxel's label breaks ties), and the
// value is the trilinear interpolation of the winning label's voxels only, renormalised. That
// value is a convex combination of values inside one band, so it lies in that band: no sample
// is ever classified as a tissue none of its voxels has. The winning label's region is the 0.5
// level set of its trilinearly interpolated indicator, so borders stay smooth (not voxel
// blocks). Inside one tissue the result is the plain trilinear value. The labels come from the
// bands, so the paper's plain banded RAW renders without a label map.
//
// The value stays within the range of the cell's voxels, so the min-max brick grid of the plain
// sampler stays valid for skipping. Gradients (shading) come from the wrapped base sampler.
#include <cstdint>

#include "core/hd.hpp"
#include "core/math.hpp"
#include "render/kernel/kmath.hpp"
#include "render/kernel/sampler.hpp"

namespace ll::render {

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
};

// Base: TrilinearSampler<T> or PrecomputedGradientSampler<T> (data, shape, slope, intercept,
// gradient()).
template <class T, class Base>
struct LabeledSampler {
  using Value = float;
  Base base;
  LabelBandsView labels;

  LL_HD_INLINE float sample(Vec3f p) const {
    Cell c = base.shape.cell(p);
    const T* d = base.data + c.base;
    const std::int64_t off[8] = {0, c.dx, c.dy, c.dy + c.dx, c.dz, c.dz + c.dx, c.dz + c.dy, c.dz + c.dy + c.dx};
    const float gx[2] = {1.f - c.fx, c.fx}, gy[2] = {1.f - c.fy, c.fy}, gz[2] = {1.f - c.fz, c.fz};
    float v[8], w[8];
    int lab[8];
    float lw[LabelBandsView::kMax + 1];
    for (int j = 0; j <= LabelBandsView::kMax; ++j) lw[j] = 0.f;
    int nearest = 0;
    float wNearest = -1.f;
    for (int i = 0; i < 8; ++i) {
      v[i] = float(d[off[i]]) * base.slope + base.intercept;
      w[i] = gx[i & 1] * gy[(i >> 1) & 1] * gz[(i >> 2) & 1];
      lab[i] = labels.labelOf(v[i]);
      lw[lab[i]] += w[i];
      if (w[i] > wNearest) {
        wNearest = w[i];
        nearest = i;
      }
    }
    // Winner: the largest label weight; the nearest voxel's label on a tie (so a voxel centre
    // always gets its own label).
    int best = lab[nearest];
    for (int j = 0; j <= labels.count; ++j)
      if (lw[j] > lw[best]) best = j;
    if (lw[best] >= 1.f - 1e-6f) {  // one label in the whole cell: plain trilinear
      float s = 0.f;
      for (int i = 0; i < 8; ++i) s += w[i] * v[i];
      return s;
    }
    float s = 0.f;
    for (int i = 0; i < 8; ++i)
      if (lab[i] == best) s += w[i] * v[i];
    return lw[best] > 0.f ? s / lw[best] : v[nearest];
  }
  LL_HD_INLINE Vec3f gradient(Vec3f p) const { return base.gradient(p); }
};

}  // namespace ll::render
