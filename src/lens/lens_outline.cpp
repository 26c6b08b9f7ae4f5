#include "lens/lens_outline.hpp"

#include <algorithm>
#include <cmath>

namespace ll {

void drawLensOutline(Image& img, const LensSet& s, const LensOutlineStyle& style) {
  for (int l = 0; l < s.count; ++l) {
    const Lens& L = s.lenses[l];
    // Only the rows and columns the ring can reach (its bounding box), not the whole image.
    const float half =
        std::max(L.radius, L.radius * (L.shape == LensShape::RoundedRect && L.aspect > 0.f ? L.aspect : 1.f));
    const float reach = half + style.outer + 1.f;
    // Clamped in float before the conversion, so a lens far off the image is no overflow.
    auto span = [](float lo, float hi, int n, int& i0, int& i1) {
      i0 = int(std::clamp(std::floor(lo), 0.f, float(n)));
      i1 = int(std::clamp(std::ceil(hi) + 1.f, 0.f, float(n)));
    };
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    if (!(reach > 0.f) || !std::isfinite(L.cx) || !std::isfinite(L.cy)) continue;  // no ring
    span(L.cx - reach, L.cx + reach, img.width(), x0, x1);
    span(L.cy - reach, L.cy + reach, img.height(), y0, y1);
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const float d = lensSignedDistance(L, float(x) + 0.5f, float(y) + 0.5f);
        if (d >= style.inner && d < style.outer) img.at(x, y) = style.colour;
      }
  }
}

}  // namespace ll
