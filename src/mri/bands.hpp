#pragma once
// Band remap (paper Sect. 2.1, DESIGN.md): each tissue's intensities are mapped linearly from
// its robust range (default 0.5-99.5 percentiles of that tissue's voxels) into its own band of
// a 12-bit range; background is 0 and the gaps between bands stay empty, so a disjoint
// transfer function can pick each tissue by value alone.
#include <string>
#include <vector>

#include "mri/grid.hpp"

namespace ll::mri {

struct Band {
  std::string name;     // "csf", "gm", "wm"
  std::uint8_t label;   // value in the label map (FAST: 1 CSF, 2 GM, 3 WM)
  std::uint16_t lo, hi; // output range, inclusive
};

struct BandSet {
  std::vector<Band> bands{{"csf", 1, 1, 1892}, {"gm", 2, 1900, 3013}, {"wm", 3, 3020, 4095}};
  double lowPercentile = 0.5, highPercentile = 99.5;
  // Throws InputError(field "bands") unless 0 < lo <= hi <= 4095 and the bands are disjoint.
  void validate() const;
};

struct BandMapping {
  std::string name;
  std::uint8_t label = 0;
  std::uint16_t lo = 0, hi = 0;   // output band
  double srcLo = 0, srcHi = 0;    // robust input range mapped onto [lo, hi]
  std::int64_t voxels = 0;
};

struct LayeredVolume {
  Grid<std::uint16_t> layers;     // 0 background, else inside exactly one band
  std::vector<BandMapping> mapping;
};

// intensity: (bias-corrected) image; labels: 0 background, else the band labels.
LayeredVolume remapBands(const FloatGrid& intensity, const MaskGrid& labels, const BandSet& bands);

// The layered volume of an intensity image with an existing label map (e.g. FAST's seg: 1 CSF,
// 2 GM, 3 WM), no segmentation run: the labels are resampled onto the intensity's grid
// (labelsOnGrid) and the intensities band-remapped; uint16 on the intensity's grid.
Volume layerByLabels(const Volume& intensity, const Volume& labels, const BandSet& bands);

// A guess from the values alone, for a volume that comes without its layers.json: every voxel is
// 0 or inside one of the bands, at least two bands are used, and the type is an integer type.
// A layered volume with its layers.json (mri/outputs.hpp) needs no guess.
bool looksLayered(const Volume& volume, const BandSet& bands);

// Parses "lo,hi" limits (e.g. "1,1892") as given on the command line.
std::pair<std::uint16_t, std::uint16_t> parseBandLimits(const std::string& text, const std::string& field);

}  // namespace ll::mri
