#pragma once
// A thin ring drawn just outside each lens window over a rendered image, so the lens is visible
// in a still picture (`layerlens figures`). Only the ring's pixels change: the render inside and
// around it stays as it was.
#include "core/image.hpp"
#include "lens/lens.hpp"

namespace ll {

struct LensOutlineStyle {
  Rgba8 colour{250, 210, 60, 255};
  // The ring covers the pixels whose centres lie in [inner, outer) pixels outside the window's
  // edge (lensSignedDistance), so it never covers a pixel of the window itself.
  float inner = 0.5f, outer = 2.5f;
};

void drawLensOutline(Image& image, const LensSet& lenses, const LensOutlineStyle& style = {});

}  // namespace ll
