#pragma once
// Host-side transfer function: named trapezoid bands plus the combination mode.
// (Owned by the transfer module, issue 3: JSON, presets and the automatic TF build on this.)
#include <string>
#include <vector>

#include "transfer/trapezoid.hpp"

namespace ll {

struct Band {
  std::string name;
  Trapezoid shape;
};

struct TransferFunction {
  std::string name;
  TfMode mode = TfMode::Overlapping;
  std::vector<Band> bands;
  // Distance (in voxels of the volume's smallest spacing) over which a band's opacity applies.
  float opacityUnitVoxels = 1.f;

  Rgbaf evaluate(float value) const;
  // Index of the band with this name, or -1.
  int bandIndex(const std::string& name) const;
  // Value range over which any band is non-zero: [min b0, max b3].
  void support(float& lo, float& hi) const;
};

}  // namespace ll
