#pragma once
// An initial transfer function from a volume's histogram, for when the user gives none.
//
// Peaks and valleys of the smoothed log-histogram become trapezoids: a peak's plateau spans its
// half-maximum width, neighbouring peaks' ramps cross at the valley between them (smoothstep
// ramps that cross over the same interval sum to 1, so the opacity blends from one band to the
// next), a background peak at the bottom of the range (air, zero padding) gets no band, and a
// long tail above the last peak (bone in CT, fat in T1) gets a "dense" band of its own.
// Opacity rises with value (faint outer soft tissue, opaque bone).
#include <string>

#include "core/volume.hpp"
#include "transfer/transfer_function.hpp"

namespace ll {

struct AutoTfOptions {
  int bins = 256;                // histogram bins (integer data with a smaller range: one per value)
  double smoothBins = 2.0;       // Gaussian sigma of the smoothing, in bins
  double prominence = 0.35;      // minimum peak prominence in the natural-log histogram
  double backgroundEdge = 0.02;  // a peak this close (fraction of bins) to the minimum is background
  double footFraction = 0.02;    // a peak's outer feet: where the count falls to this fraction of it
  double footSlope = 0.05;       // ... or where the log-count falls by less than this per bin
  double tailFraction = 0.02;    // a tail holding at least this fraction of the foreground gets a band
  float minOpacity = 0.05f, maxOpacity = 0.6f;
};

TransferFunction autoTransferFunction(const Volume& volume, const AutoTfOptions& options = {});
// The same from a histogram (counts over [lo, hi)); the volume version builds the histogram.
TransferFunction autoTransferFunction(const Histogram& histogram, const AutoTfOptions& options = {});

}  // namespace ll
