#pragma once
// Classification policies for the march loop.
//
// A Classifier is a plain object with
//   PerRay forRay(const RayContext&) const;
// and the per-ray object PerRay has
//   Rgbaf classify(Value v, float tMm) const;    colour (not premultiplied) and the opacity of
//                                                ONE step (already corrected for the step)
//   bool regionVisible(int brick, float lo, float hi) const;
//                                                can any value in [lo, hi] be non-zero for THIS
//                                                ray? (empty-space skipping asks it per brick)
// The lens (issue 5) provides its own: inside its screen-space cone it keeps one band, so a
// region that is empty under the context TF may be visible through the lens, and the reverse.
#include <cstdint>

#include "core/hd.hpp"
#include "render/kernel/kmath.hpp"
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

// The plain TF classifier: one step-corrected table for every ray; brick visibility comes from
// the per-brick flags the backend classified when the TF last changed.
struct TfClassifier {
  TfTableView table;                  // step-corrected opacities
  OpacityRangeView range;             // over `table`, for bricks without flags
  const std::uint8_t* brickVisible = nullptr;

  struct PerRay {
    const TfClassifier* c;
    LL_HD_INLINE Rgbaf classify(float v, float /*tMm*/) const { return c->table.lookup(v); }
    LL_HD_INLINE bool regionVisible(int brick, float lo, float hi) const {
      return c->brickVisible ? c->brickVisible[brick] != 0 : c->range.any(lo, hi);
    }
  };
  LL_HD_INLINE PerRay forRay(const RayContext&) const { return PerRay{this}; }
};

}  // namespace ll::render
