#include "transfer/baked_tf.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace ll {

BakedTf::BakedTf(const TransferFunction& tf, float lo, float hi, const BakeOptions& o) : tf_(tf), lo_(lo), hi_(hi) {
  if (!(hi_ > lo_)) hi_ = lo_ + 1.f;
  size_ = o.size;
  if (size_ <= 0) {
    // One entry per integer step for integer-like ranges, at least 256, at most 4096.
    size_ = int(std::clamp(std::ceil(double(hi_) - double(lo_)) + 1.0, 256.0, 4096.0));
  }
  LL_CHECK_LE(2, size_);
  std::vector<Trapezoid> shapes;
  for (const auto& b : tf.bands) shapes.push_back(b.shape);
  const int k = int(shapes.size());
  entries_.resize(std::size_t(size_));
  if (o.perBand) bandEntries_.resize(std::size_t(size_) * std::size_t(k));
  for (int i = 0; i < size_; ++i) {
    float v = lo_ + (hi_ - lo_) * float(i) / float(size_ - 1);
    entries_[std::size_t(i)] = evaluateTrapezoids(shapes.data(), k, tf.mode, v);
    if (o.perBand)
      for (int j = 0; j < k; ++j) {
        const Trapezoid& t = shapes[std::size_t(j)];
        float a = trapezoidWeight(t, v) * t.opacity;
        bandEntries_[std::size_t(j) * std::size_t(size_) + std::size_t(i)] = Rgbaf{t.r, t.g, t.b, std::min(a, 1.f)};
      }
  }
  (void)o.preintegrated;  // the transfer module adds the pre-integrated table
}

TfTableView BakedTf::view() const {
  TfTableView v;
  v.entries = entries_.data();
  v.size = size_;
  v.lo = lo_;
  v.hi = hi_;
  v.opacityUnit = tf_.opacityUnitVoxels;
  v.bandEntries = bandEntries_.empty() ? nullptr : bandEntries_.data();
  v.bandCount = bandEntries_.empty() ? 0 : int(tf_.bands.size());
  v.preint = preint_.empty() ? nullptr : preint_.data();
  v.preintSize = preintSize_;
  return v;
}

}  // namespace ll
