#pragma once
// Tissue segmentation after Zhang, Brady & Smith, "Segmentation of brain MR images through a
// hidden Markov random field model and the expectation-maximization algorithm", IEEE TMI 20(1)
// 2001 (FSL FAST) -- implemented from the paper:
//   * k-means initialisation of n Gaussian classes on the brain's intensities;
//   * EM with a Potts MRF prior solved by mean field: q_i(k) ∝ π_k N(log(y_i + 1); μ_k, σ_k)
//     exp(-β Σ_j w_ij (1 - q_j(k))), j over the 26 neighbours, w_ij = 1 / d_ij (mm), the
//     Gaussians on log intensities as FAST's (options switch each choice back);
//   * optionally, a multiplicative bias field estimated inside the loop (Wells et al. 1996, as
//     FAST does): the weighted residual log y - log Σ_k q_k μ_k is smoothed with a Gaussian
//     of the given FWHM and divided out;
//   * partial-volume fractions from a mixel model: pure classes plus mixtures of intensity
//     neighbours (fraction a uniform in (0,1)), posterior-expected fractions per class.
// Classes are ordered by mean intensity: for a T1, 1 = CSF, 2 = GM, 3 = WM (FAST's values).
#include <vector>

#include "core/progress.hpp"
#include "mri/grid.hpp"

namespace ll::mri {

struct SegmentationOptions {
  int classes = 3;             // FAST -n
  double beta = 0.1;           // MRF strength per unit neighbour weight (FAST -H is similar in spirit)
  int iterations = 15;         // EM / mean-field iterations
  bool biasCorrection = true;  // in-loop bias field (FAST's default: on)
  double biasFwhmMm = 20.0;    // FAST -l
  bool tiedVariance = false;   // one pooled variance for all classes
  // FAST's choices (FAST4 source and Zhang et al. 2001): the class Gaussians of the EM / MRF
  // live on log(y + 1), which widens the dark CSF class against GM (MNI152 vs FAST seg: CSF
  // 0.849 -> 0.886, GM 0.893 -> 0.902); the partial volumes still use the intensities.
  bool logIntensities = true;
  // Neighbour weight 1 / distance in mm, as FAST's (halves the MRF on a 2 mm grid); false: (min spacing) / distance.
  bool weightsPerMm = true;
  // Mixing proportions pi_k in the posterior. FAST's HMRF posterior has none (only the MRF prior):
  // false reproduces FAST's seg far closer (MNI152 CSF/GM 0.98/0.95) but costs ICBM 2009a GM 0.08.
  bool classPriors = true;
  bool labelsFromPve = true;   // hard labels = argmax of the PVE fractions (FAST pveseg); measured better on MNI152 than the MRF posterior
  int threads = 0;
};

struct SegmentationResult {
  MaskGrid labels;             // 0 outside the mask, 1..classes by increasing mean
  std::vector<FloatGrid> pve;  // one per class, fractions in [0, 1], sum 1 inside the mask
  FloatGrid corrected;         // input divided by the bias field (input where correction is off)
  FloatGrid bias;              // multiplicative field (1 where correction is off)
  std::vector<double> mean, sd, prior;  // final class parameters (corrected intensities)
  int iterationsRun = 0;
};

SegmentationResult segmentTissues(const FloatGrid& image, const MaskGrid& mask, const SegmentationOptions& options,
                                  const Sinks& sinks = {});

// Smooths a weighted field: (G * (w f)) / (G * w) with a Gaussian of the given FWHM (mm),
// evaluated on a coarse grid (~4 mm) and interpolated back. Where the weight vanishes, 0.
FloatGrid smoothWeighted(const FloatGrid& f, const FloatGrid& w, double fwhmMm);

}  // namespace ll::mri
