#include "render/common/step_tables.hpp"

#include <algorithm>
#include <cstring>

#include "render/kernel/shading.hpp"

namespace ll::render {

std::vector<std::int32_t> opacityPrefix(const Rgbaf* e, int size) {
  std::vector<std::int32_t> p(std::size_t(size) + 1, 0);
  for (int i = 0; i < size; ++i) p[std::size_t(i) + 1] = p[std::size_t(i)] + (e[i].a > 0.f ? 1 : 0);
  return p;
}

namespace {
// The half-precision copy of a table for the ray packets (4 x binary16 per entry, round to
// nearest; a non-zero opacity stays non-zero, so it is zero exactly where the float table's is).
void toHalf(const std::vector<Rgbaf>& entries, std::vector<std::uint16_t>& half) {
  half.resize(entries.size() * 4);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Rgbaf& e = entries[i];
    const float c[4] = {e.r, e.g, e.b, e.a};
    for (int j = 0; j < 4; ++j) {
      const _Float16 h = static_cast<_Float16>(c[j]);
      std::uint16_t u;
      std::memcpy(&u, &h, sizeof u);
      if (j == 3 && c[j] > 0.f && u == 0) u = 1;  // the smallest positive (subnormal) half
      half[i * 4 + std::size_t(j)] = u;
    }
  }
}
}  // namespace

StepTables::StepTables(const TfTableView& baked, float exponent) : src_(baked), exponent_(exponent) {
  const int n = baked.size;
  entries_.resize(std::size_t(n));
  for (int i = 0; i < n; ++i) {
    Rgbaf e = baked.entries[i];
    e.a = correctOpacity(e.a, exponent);
    entries_[std::size_t(i)] = e;
  }
  prefix_ = opacityPrefix(entries_.data(), n);
  toHalf(entries_, half_);
  if (baked.hasPreintegrated()) {
    // Pre-integrated entries are per opacity unit too; the same correction is exact for them
    // (tf_table.hpp).
    const std::size_t nn = std::size_t(baked.preintSize) * std::size_t(baked.preintSize);
    preint_.resize(nn);
    for (std::size_t i = 0; i < nn; ++i) {
      Rgbaf e = baked.preint[i];
      e.a = correctOpacity(e.a, exponent);
      preint_[i] = e;
    }
    toHalf(preint_, halfPreint_);
  }
  bandCount_ = baked.bandEntries ? baked.bandCount : 0;
  if (bandCount_ > 0) {
    bands_.resize(std::size_t(n) * std::size_t(bandCount_));
    bandPrefix_.resize((std::size_t(n) + 1) * std::size_t(bandCount_));
    for (int b = 0; b < bandCount_; ++b) {
      for (int i = 0; i < n; ++i) {
        Rgbaf e = baked.bandEntries[std::size_t(b) * std::size_t(n) + std::size_t(i)];
        e.a = correctOpacity(e.a, exponent);
        bands_[std::size_t(b) * std::size_t(n) + std::size_t(i)] = e;
      }
      auto p = opacityPrefix(bands_.data() + std::size_t(b) * std::size_t(n), n);
      std::copy(p.begin(), p.end(), bandPrefix_.begin() + std::ptrdiff_t(b) * (n + 1));
    }
  }
}

TfTableView StepTables::view() const {
  TfTableView v = src_;
  v.entries = entries_.data();
  v.bandEntries = bands_.empty() ? nullptr : bands_.data();
  v.bandCount = bandCount_;
  v.preint = preint_.empty() ? nullptr : preint_.data();
  v.preintSize = preint_.empty() ? 0 : src_.preintSize;
  v.bandPreint = nullptr;  // per-band pre-integrated tables are not step-corrected here
  return v;
}

OpacityRangeView StepTables::range() const { return OpacityRangeView{prefix_.data(), src_.size, src_.lo, src_.hi}; }

OpacityRangeView StepTables::bandRange(int band) const {
  return OpacityRangeView{bandPrefix_.data() + std::ptrdiff_t(band) * (src_.size + 1), src_.size, src_.lo, src_.hi};
}

}  // namespace ll::render
