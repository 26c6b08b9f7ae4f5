#pragma once
// Analytic head phantom for the MRI tests: concentric spheres (WM core, GM shell, CSF shell =
// around the brain), a dark gap (skull), a bright scalp shell, zero background. Optional Gaussian
// noise (fixed seed) and a smooth multiplicative bias field.
#include <cmath>
#include <cstdint>
#include <random>

#include "mri/grid.hpp"

namespace ll::test {

struct PhantomSpec {
  Dims dims{72, 80, 72};
  Vec3 spacing{2.0, 2.0, 2.0};
  double rVent = 12, rWm = 36, rGm = 50, rCsf = 53, rSkull = 60, rScalp = 67;  // mm
  double wm = 110, gm = 70, csf = 25, skull = 8, scalp = 100;
  double noise = 3.0;   // standard deviation
  double bias = 0.0;    // peak-to-peak relative bias along i (0.2 = +-10 %)
  unsigned seed = 7;
};

struct Phantom {
  mri::FloatGrid image;
  mri::MaskGrid brain;   // r < rGm: the brain (WM core with a CSF ventricle, GM shell)
  mri::MaskGrid labels;  // 0 bg, 1 CSF (ventricle and outer shell), 2 GM, 3 WM
};

inline Phantom makePhantom(const PhantomSpec& s) {
  Phantom p{mri::FloatGrid(s.dims, s.spacing), mri::MaskGrid(s.dims, s.spacing), mri::MaskGrid(s.dims, s.spacing)};
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const Vec3 c(0.5 * double(s.dims.x - 1) * s.spacing.x, 0.5 * double(s.dims.y - 1) * s.spacing.y,
               0.5 * double(s.dims.z - 1) * s.spacing.z);
  for (std::int64_t k = 0; k < s.dims.z; ++k)
    for (std::int64_t j = 0; j < s.dims.y; ++j)
      for (std::int64_t i = 0; i < s.dims.x; ++i) {
        Vec3 q(double(i) * s.spacing.x, double(j) * s.spacing.y, double(k) * s.spacing.z);
        double r = length(q - c);
        double v = 0;
        std::uint8_t lab = 0;
        if (r < s.rVent) { v = s.csf; lab = 1; }
        else if (r < s.rWm) { v = s.wm; lab = 3; }
        else if (r < s.rGm) { v = s.gm; lab = 2; }
        else if (r < s.rCsf) { v = s.csf; lab = 1; }
        else if (r < s.rSkull) v = s.skull;
        else if (r < s.rScalp) v = s.scalp;
        double b = 1.0 + s.bias * (double(i) / double(s.dims.x - 1) - 0.5);
        if (v > 0) v = std::max(0.0, v * b + s.noise * g(rng));
        p.image(i, j, k) = float(v);
        p.labels(i, j, k) = lab;
        p.brain(i, j, k) = r < s.rGm ? 1 : 0;
      }
  return p;
}

}  // namespace ll::test
