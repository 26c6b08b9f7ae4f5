#pragma once
// Step-corrected TF tables: the baked table with every opacity corrected once for the frame's
// step (a' = 1 - (1 - a)^(step / unit)), so the march does no powf per sample (the 2-D
// pre-integrated table too, when the baked TF has one). Also the
// per-band tables (corrected the same way, for the lens) and the O(1) "any opacity in [lo, hi]"
// prefix counts. Cheap (a few thousand entries); rebuilt when the TF or the step changes.
#include <cstdint>
#include <vector>

#include "render/kernel/classifier.hpp"
#include "transfer/tf_table.hpp"

namespace ll::render {

class StepTables {
 public:
  StepTables() = default;
  StepTables(const TfTableView& baked, float opacityExponent);
  float exponent() const { return exponent_; }
  // Same layout as the baked view, alphas corrected for one step.
  TfTableView view() const;
  OpacityRangeView range() const;                // over the combined table
  OpacityRangeView bandRange(int band) const;    // over band `band` alone
  int bandCount() const { return bandCount_; }
  // The combined table in IEEE binary16, r g b a per entry (the ray packets gather one 8-byte
  // entry per lookup instead of four floats).
  const std::uint16_t* halfEntries() const { return half_.empty() ? nullptr : half_.data(); }
  // Bytes the tables hold (CpuRenderer::memoryBytes).
  std::size_t bytes() const {
    return (entries_.capacity() + bands_.capacity() + preint_.capacity()) * sizeof(Rgbaf) +
           (prefix_.capacity() + bandPrefix_.capacity()) * sizeof(std::int32_t) + (half_.capacity() + halfPreint_.capacity()) * sizeof(std::uint16_t);
  }
  // The pre-integrated table in binary16 likewise (null without one).
  const std::uint16_t* halfPreint() const { return halfPreint_.empty() ? nullptr : halfPreint_.data(); }

 private:
  TfTableView src_;
  float exponent_ = 0.f;
  int bandCount_ = 0;
  std::vector<Rgbaf> entries_, bands_, preint_;
  std::vector<std::int32_t> prefix_, bandPrefix_;
  std::vector<std::uint16_t> half_, halfPreint_;
};

// prefix[i] = number of entries < i with alpha > 0 (size + 1 values).
std::vector<std::int32_t> opacityPrefix(const Rgbaf* entries, int size);

}  // namespace ll::render
