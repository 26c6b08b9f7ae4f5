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
#include "render/kernel/lanes.hpp"
#include "render/kernel/sampler.hpp"

namespace ll::render {

// (LabelBandsView, the label intervals, and the rule itself, labeledValueLane, live in lanes.hpp:
// the ray packets run the same code in SIMD lanes.)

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
    float v[8];
    for (int i = 0; i < 8; ++i) v[i] = float(d[off[i]]) * base.slope + base.intercept;
    return labeledValueLane<ScalarLane>(labels, v, c.fx, c.fy, c.fz);
  }
  LL_HD_INLINE Vec3f gradient(Vec3f p) const { return base.gradient(p); }
};

}  // namespace ll::render
