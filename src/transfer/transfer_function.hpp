#pragma once
// Host-side transfer function: named trapezoid bands plus the combination mode.
// JSON files, presets (tf_io.hpp) and the automatic TF (auto_tf.hpp) build on this.
#include <string>
#include <vector>

#include "transfer/trapezoid.hpp"

namespace ll {

class Volume;

struct Band {
  std::string name;
  Trapezoid shape;
};

// What the band positions b0..b3 are measured in. Presets for data whose range is not known in
// advance (raw T1 MRI: uint8 0..255 here, int16 0..10000 elsewhere) use Fraction or Percentile;
// resolveUnits() turns them into data units once a volume is known. Renderers need Data.
enum class TfUnits : int {
  Data = 0,        // data units (HU for CT)
  Fraction = 1,    // 0..1 of the volume's value range [min, max]
  Percentile = 2,  // 0..100 percentiles of the voxels above the volume's minimum (background)
};

struct TransferFunction {
  std::string name;
  std::string description;  // one line, shown by `layerlens tf list`
  TfMode mode = TfMode::Overlapping;
  TfUnits units = TfUnits::Data;
  std::vector<Band> bands;
  // Distance (in voxels of the volume's smallest spacing) over which a band's opacity applies.
  float opacityUnitVoxels = 1.f;

  Rgbaf evaluate(float value) const;
  // Index of the band with this name, or -1.
  int bandIndex(const std::string& name) const;
  // Value range over which any band is non-zero: [min b0, max b3].
  void support(float& lo, float& hi) const;
  // The bands' shapes, in order (what the kernel evaluates).
  std::vector<Trapezoid> shapes() const;
};

// Checks the rules of docs/transfer.md and throws ll::InputError(file, "bands[2].b1", rule) on
// the first one broken: b0 <= b1 <= b2 <= b3, finite numbers, opacity and colour in [0, 1],
// names unique and non-empty, disjoint-mode bands that do not overlap, opacityUnitVoxels > 0.
void validateTransferFunction(const TransferFunction& tf, const std::string& file = {});

// True when bands a and b are both non-zero at some value (open supports intersect, or they
// touch at a value where both are steps).
bool bandsOverlap(const Trapezoid& a, const Trapezoid& b);

// Data-unit copy of tf for this volume (identity when tf.units == Data).
TransferFunction resolveUnits(const TransferFunction& tf, const Volume& volume);

}  // namespace ll
