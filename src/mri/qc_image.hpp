#pragma once
// The QC picture of `layerlens mri`: sagittal, coronal and axial slices through the brain's
// centre, side by side, in anatomical orientation taken from worldFromVoxel (superior up;
// anterior up in the axial panel; patient right on the image right in the coronal and axial
// panels, anterior on the right in the sagittal panel), square mm pixels. Tissue labels are
// tinted (CSF blue, GM green, WM yellow) and the mask outline is drawn in red.
#include "core/image.hpp"
#include "mri/grid.hpp"

namespace ll::mri {

struct QcOptions {
  int panelPixels = 320;   // longest side of each panel
  float labelAlpha = 0.35f;
};

// labels may be empty (dims 0): then only the outline is drawn.
Image makeQcImage(const FloatGrid& image, const MaskGrid& mask, const MaskGrid& labels, const Mat4& worldFromVoxel,
                  const QcOptions& options = {});

}  // namespace ll::mri
