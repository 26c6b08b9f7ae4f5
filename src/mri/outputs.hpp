#pragma once
// What `layerlens mri` writes, as Volumes on the input's grid and geometry plus the JSON
// sidecar text. File names follow FSL (bet/fast): brain_mask, brain, seg (1 CSF, 2 GM, 3 WM),
// pve_csf/gm/wm (pve_0.. for other class counts), biascorr, and layers (+ layers.json).
#include <string>
#include <vector>

#include "core/volume.hpp"
#include "mri/pipeline.hpp"

namespace ll::mri {

struct NamedVolume {
  std::string file;  // e.g. "brain_mask.nii.gz"
  Volume volume;
};

std::vector<NamedVolume> pipelineVolumes(const PipelineResult& result, const Volume& input, int classes);

// layers.json: format tag, the 12-bit range, background value, the label file, the bands
// (name, label, output range, robust input range, voxel count), the TF preset that matches
// ("mri-layers"), class statistics and stage timings.
std::string layersJson(const PipelineResult& result, const PipelineOptions& options, const std::string& inputPath);

}  // namespace ll::mri
