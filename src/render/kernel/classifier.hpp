#pragma once
// Classification policies for the march loop.
//
// A Classifier is a plain object with
//   PerRay forRay(const RayContext&) const;
// and the per-ray object PerRay has
//   Rgbaf classify(Value v, float tMm);          colour (not premultiplied) and the opacity of
//                                                ONE step (already corrected for the step);
//                                                called in ray order (it may keep state)
//   bool regionVisible(int brick, float lo, float hi) const;
//                                                can any value in [lo, hi] be non-zero for THIS
//                                                ray? (empty-space skipping asks it per brick)
// The lens (issue 5) provides its own: inside its screen-space cone it keeps one band, so a
// region that is empty under the context TF may be visible through the lens, and the reverse.
#include <cstdint>

#include "core/hd.hpp"
#include "render/kernel/kmath.hpp"
#include "render/kernel/lanes.hpp"
#include "render/kernel/render_params.hpp"
#include "transfer/tf_table.hpp"

namespace ll::render {

// "Is the table non-zero anywhere in [lo, hi]?" in O(1): prefix[i] counts the entries < i with
// non-zero opacity (size + 1 ints). Same index mapping as TfTableView; because the table is
// interpolated linearly, the range is widened to the enclosing entries.
struct OpacityRangeView {
  const std::int32_t* prefix = nullptr;
  int size = 0;
  float lo = 0.f, hi = 1.f;

  LL_HD_INLINE bool any(float vlo, float vhi) const {
    if (prefix == nullptr || size < 2) return true;
    float s = float(size - 1) / (hi - lo);
    float a = kclamp((vlo - lo) * s, 0.f, float(size - 1));
    float b = kclamp((vhi - lo) * s, 0.f, float(size - 1));
    int i0 = int(a);                 // floor (a >= 0)
    int i1 = kmini(int(b) + 1, size - 1);  // ceil, conservatively
    return prefix[i1 + 1] - prefix[i0] > 0;
  }
};

// Table entry fetch for the scalar lane (lanes.hpp's lookups take the loads as a policy: pointer
// loads here and in CUDA, gathers in the ray packets).
struct EntryFetch {
  const Rgbaf* e;
  LL_HD_INLINE RgbaL<float> operator()(int i) const {
    const Rgbaf& x = e[i];
    return RgbaL<float>{x.r, x.g, x.b, x.a};
  }
  LL_HD_INLINE void pair(int i, RgbaL<float>& a, RgbaL<float>& b) const {
    a = (*this)(i);
    b = (*this)(i + 1);
  }
};

// 1-D lookup in table entries e laid out as t (scale: t.scale(), computed once per ray).
LL_HD_INLINE Rgbaf lookupTable(const TfTableView& t, const Rgbaf* e, float v, float scale) {
  if (t.size < 2) return e[0];
  const RgbaL<float> c = lookupLane<ScalarLane>(EntryFetch{e}, v, t.lo, scale, t.size);
  return Rgbaf{c.r, c.g, c.b, c.a};
}

// Pre-integrated lookup (front, back) in t.preint (scale: t.preintScale()).
LL_HD_INLINE Rgbaf lookupPreintTable(const TfTableView& t, float front, float back, float scale) {
  const RgbaL<float> c = lookupPreintLane<ScalarLane>(EntryFetch{t.preint}, front, back, t.lo, scale, t.preintSize);
  return Rgbaf{c.r, c.g, c.b, c.a};
}

// The plain TF classifier: one step-corrected table for every ray; brick visibility comes from
// the per-brick flags the backend classified when the TF last changed.
//
// Pre-integrated (Engel et al. 2001, RenderSettings::preintegrated): a sample stands for the
// ray segment from the previous sample to it, classified by the 2-D table over (front, back)
// values (table.preint, step-corrected like the 1-D table), so a layer thinner than the step
// that the ray crosses between two samples still adds its colour and opacity. After a skipped
// brick (the previous sample was not taken, t jumped) the segment starts at the sample's own
// value: the skipped values had zero opacity.
struct TfClassifier {
  TfTableView table;                  // step-corrected opacities (and pre-integrated table)
  OpacityRangeView range;             // over `table`, for bricks without flags
  const std::uint8_t* brickVisible = nullptr;
  bool preintegrated = false;         // use table.preint (must be set)
  float stepMm = 0.f;                 // the frame's step (to see that a sample follows the last)

  struct PerRay {
    static constexpr bool kBrickFlags = true;  // regionVisible = the brick flags (march.hpp)
    const TfClassifier* c;
    float scale;  // table entries per value unit (once per ray, not a division per sample)
    float prevV = 0.f, prevT = -3.0e38f;
    LL_HD_INLINE Rgbaf classify(float v, float tMm) {
      if (!c->preintegrated) return lookupTable(c->table, c->table.entries, v, scale);
      const float front = preintFront(v, tMm, prevV, prevT, c->stepMm);
      prevV = v;
      prevT = tMm;
      return lookupPreintTable(c->table, front, v, scale);
    }
    LL_HD_INLINE bool regionVisible(int brick, float lo, float hi) const {
      return c->brickVisible ? c->brickVisible[brick] != 0 : c->range.any(lo, hi);
    }
  };
  LL_HD_INLINE PerRay forRay(const RayContext&) const {
    return PerRay{this, preintegrated ? table.preintScale() : table.scale()};
  }
};

}  // namespace ll::render
