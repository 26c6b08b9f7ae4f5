#pragma once
// A transfer function baked into lookup tables for the kernel (owns the memory).
#include <vector>

#include "transfer/tf_table.hpp"
#include "transfer/transfer_function.hpp"

namespace ll {

struct BakeOptions {
  int size = 0;                 // 0: chosen from the range (one entry per integer value up to 4096)
  bool perBand = true;          // also bake one table per band (used by the lens)
  bool preintegrated = false;   // also bake the 2-D pre-integrated table (Engel et al. 2001)
  int preintSize = 256;         // entries per axis of the pre-integrated table (256^2 * 16 B = 1 MiB)
};

class BakedTf {
 public:
  BakedTf() = default;
  // Tables cover real values [lo, hi] (usually the volume's value range). tf must be in data
  // units (resolveUnits() first); a Fraction/Percentile TF is a programmer error.
  BakedTf(const TransferFunction& tf, float lo, float hi, const BakeOptions& options = {});
  TfTableView view() const;
  const TransferFunction& source() const { return tf_; }
  int size() const { return size_; }
  int preintSize() const { return preintSize_; }

  // Table size chosen for a range when BakeOptions::size is 0: one entry per integer value,
  // at least 256 and at most 4096 (so 12-bit data get one entry per value).
  static int autoSize(float lo, float hi);
  // The same, grown (up to 16384 entries) where a narrow smoothstep ramp needs finer entries for
  // the interpolated table to stay within 1e-3 of direct evaluation (steps cannot be met by any
  // table; linear ramps are interpolated exactly between their corners).
  static int autoSize(const TransferFunction& tf, float lo, float hi);

 private:
  void bakePreintegrated(int n);
  TransferFunction tf_;
  float lo_ = 0, hi_ = 1;
  int size_ = 0;
  int preintSize_ = 0;
  std::vector<Rgbaf> entries_, bandEntries_, preint_, bandPreint_;
};

}  // namespace ll
