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
    const int x0 = std::max(0, int(std::floor(L.cx - reach))),
              x1 = std::min(img.width(), int(std::ceil(L.cx + reach)) + 1);
    const int y0 = std::max(0, int(std::floor(L.cy - reach))),
              y1 = std::min(img.height(), int(std::ceil(L.cy + reach)) + 1);
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const float d = lensSignedDistance(L, float(x) + 0.5f, float(y) + 0.5f);
        if (d >= style.inner && d < style.outer) img.at(x, y) = style.colour;
      }
  }
}

}  // namespace ll
