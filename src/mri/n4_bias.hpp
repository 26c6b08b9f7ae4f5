#pragma once
// Bias field correction with ITK's N4 (Tustison et al., IEEE TMI 29(6) 2010). The only file of
// the module that includes ITK headers is n4_bias.cpp (they compile slowly).
#include <vector>

#include "core/progress.hpp"
#include "mri/grid.hpp"

namespace ll::mri {

struct N4Options {
  double shrinkToMm = 4.0;                    // fit on a grid of about this voxel size
  std::vector<unsigned> iterations{50, 50, 30};  // per fitting level (coarse to fine)
  double convergence = 1e-4;
  double initialMeshMm = 200.0;               // B-spline mesh spacing at the coarsest level
  int threads = 0;
};

struct N4Result {
  FloatGrid corrected;  // image / bias on the whole grid
  FloatGrid bias;       // multiplicative bias field (mean 1 inside the mask)
};

// mask: the voxels the field is fitted to (non-positive intensities are left out).
N4Result n4BiasCorrection(const FloatGrid& image, const MaskGrid& mask, const N4Options& options,
                          const Sinks& sinks = {});

}  // namespace ll::mri
