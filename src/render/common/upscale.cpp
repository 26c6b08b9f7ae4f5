#include "render/common/upscale.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace ll::render {

void upscaleBilinear(const Rgba8* src, int w, int h, Image& out) {
  const int W = out.width(), H = out.height();
  const float sx = float(w) / float(W), sy = float(h) / float(H);
  for (int y = 0; y < H; ++y) {
    float fy = std::clamp((float(y) + 0.5f) * sy - 0.5f, 0.f, float(h - 1));
    int y0 = int(fy), y1 = std::min(y0 + 1, h - 1);
    float ty = fy - float(y0);
    for (int x = 0; x < W; ++x) {
      float fx = std::clamp((float(x) + 0.5f) * sx - 0.5f, 0.f, float(w - 1));
      int x0 = int(fx), x1 = std::min(x0 + 1, w - 1);
      float tx = fx - float(x0);
      const Rgba8& a = src[std::size_t(y0) * w + x0];
      const Rgba8& b = src[std::size_t(y0) * w + x1];
      const Rgba8& c = src[std::size_t(y1) * w + x0];
      const Rgba8& d = src[std::size_t(y1) * w + x1];
      auto mix = [&](std::uint8_t p, std::uint8_t q, std::uint8_t r, std::uint8_t s) {
        float top = float(p) + (float(q) - float(p)) * tx, bot = float(r) + (float(s) - float(r)) * tx;
        return std::uint8_t(top + (bot - top) * ty + 0.5f);
      };
      out.at(x, y) = Rgba8{mix(a.r, b.r, c.r, d.r), mix(a.g, b.g, c.g, d.g), mix(a.b, b.b, c.b, d.b), mix(a.a, b.a, c.a, d.a)};
    }
  }
}

}  // namespace ll::render
