#pragma once
// Small analytic phantoms and TFs for the lens tests.
#include <memory>

#include "core/volume.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::test {

// n^3 uint16 volume, 1 mm voxels centred on the origin, value f(i, j, k).
template <class F>
std::shared_ptr<const Volume> makePhantom(int n, F f) {
  Mat4 w = Mat4::translation({-0.5 * (n - 1), -0.5 * (n - 1), -0.5 * (n - 1)});
  auto v = std::make_shared<Volume>(Dims{n, n, n}, VoxelType::UInt16, w);
  auto* d = v->dataAs<std::uint16_t>();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) d[v->index(i, j, k)] = std::uint16_t(f(i, j, k));
  return v;
}

// Two disjoint bands: "a" red around 1000, "b" green around 3000 (steps, no ramps).
inline TransferFunction twoBandTf(float opacityA = 0.5f, float opacityB = 0.5f) {
  TransferFunction tf;
  tf.name = "two-band";
  tf.mode = TfMode::Disjoint;
  tf.bands.push_back({"a", Trapezoid{500, 500, 1500, 1500, 1, 0, 0, opacityA}});
  tf.bands.push_back({"b", Trapezoid{2500, 2500, 3500, 3500, 0, 1, 0, opacityB}});
  return tf;
}

// The mri-layers bands (CSF [1, 1892], GM [1900, 3013], WM [3020, 4095]) with plain colours.
inline TransferFunction layersTf(float csf = 0.3f, float gm = 0.3f, float wm = 0.3f) {
  TransferFunction tf;
  tf.name = "layers";
  tf.mode = TfMode::Disjoint;
  tf.bands.push_back({"csf", Trapezoid{1, 1, 1892, 1892, 0, 0, 1, csf}});
  tf.bands.push_back({"gm", Trapezoid{1900, 1900, 3013, 3013, 1, 0, 0, gm}});
  tf.bands.push_back({"wm", Trapezoid{3020, 3020, 4095, 4095, 1, 1, 1, wm}});
  return tf;
}

}  // namespace ll::test
