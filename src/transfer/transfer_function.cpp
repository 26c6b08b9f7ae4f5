#include "transfer/transfer_function.hpp"

#include <algorithm>
#include <limits>

namespace ll {

Rgbaf TransferFunction::evaluate(float value) const {
  std::vector<Trapezoid> shapes;
  shapes.reserve(bands.size());
  for (const auto& b : bands) shapes.push_back(b.shape);
  return evaluateTrapezoids(shapes.data(), int(shapes.size()), mode, value);
}

int TransferFunction::bandIndex(const std::string& n) const {
  for (std::size_t i = 0; i < bands.size(); ++i)
    if (bands[i].name == n) return int(i);
  return -1;
}

void TransferFunction::support(float& lo, float& hi) const {
  lo = std::numeric_limits<float>::max();
  hi = std::numeric_limits<float>::lowest();
  for (const auto& b : bands) {
    if (b.shape.opacity <= 0.f) continue;
    lo = std::min(lo, b.shape.b0);
    hi = std::max(hi, b.shape.b3);
  }
  if (lo > hi) lo = hi = 0.f;
}

}  // namespace ll
