#pragma once
// RGBA8 image, row 0 at the top. The renderer's output and the PNG writer's input.
#include <cstdint>
#include <vector>

namespace ll {

struct Rgba8 {
  std::uint8_t r = 0, g = 0, b = 0, a = 0;
  bool operator==(const Rgba8&) const = default;
};

class Image {
 public:
  Image() = default;
  Image(int width, int height, Rgba8 fill = {}) : w_(width), h_(height), px_(std::size_t(width) * height, fill) {}
  int width() const { return w_; }
  int height() const { return h_; }
  Rgba8& at(int x, int y) { return px_[std::size_t(y) * w_ + x]; }
  const Rgba8& at(int x, int y) const { return px_[std::size_t(y) * w_ + x]; }
  Rgba8* data() { return px_.data(); }
  const Rgba8* data() const { return px_.data(); }
  std::size_t pixelCount() const { return px_.size(); }

 private:
  int w_ = 0, h_ = 0;
  std::vector<Rgba8> px_;
};

}  // namespace ll
