#include "mri/outputs.hpp"

#include <nlohmann/json.hpp>

namespace ll::mri {

std::vector<NamedVolume> pipelineVolumes(const PipelineResult& r, const Volume& input, int classes) {
  std::vector<NamedVolume> out;
  out.push_back({"brain_mask.nii.gz", toVolume(r.mask, input, VoxelType::UInt8)});
  // brain keeps the input's voxel type when the stored values are its real values.
  const bool plainInt = input.type() != VoxelType::Float32 && input.slope() == 1.0 && input.intercept() == 0.0;
  out.push_back({"brain.nii.gz", toVolume(r.brain, input, plainInt ? input.type() : VoxelType::Float32)});
  out.push_back({"seg.nii.gz", toVolume(r.segmentation.labels, input, VoxelType::UInt8)});
  static const char* names3[] = {"csf", "gm", "wm"};
  for (int k = 0; k < int(r.segmentation.pve.size()); ++k) {
    std::string n = classes == 3 ? names3[k] : std::to_string(k);
    out.push_back({"pve_" + n + ".nii.gz", toVolume(r.segmentation.pve[std::size_t(k)], input, VoxelType::Float32)});
  }
  out.push_back({"biascorr.nii.gz", toVolume(r.biasCorrected, input, VoxelType::Float32)});
  out.push_back({"layers.nii.gz", toVolume(r.layered.layers, input, VoxelType::UInt16)});
  for (auto& nv : out) nv.volume.meta()["description"] = "layerlens mri " + nv.file;
  return out;
}

std::string layersJson(const PipelineResult& r, const PipelineOptions& o, const std::string& inputPath) {
  nlohmann::ordered_json j;
  j["format"] = "layerlens-layers/1";
  j["volume"] = "layers.nii.gz";
  j["labels"] = "seg.nii.gz";
  j["bits"] = 12;
  j["range"] = {0, 4095};
  j["background"] = 0;
  j["tf_preset"] = "mri-layers";
  j["source"] = inputPath;
  auto& bands = j["bands"] = nlohmann::ordered_json::array();
  for (const BandMapping& m : r.layered.mapping)
    bands.push_back({{"name", m.name},
                     {"label", m.label},
                     {"range", {m.lo, m.hi}},
                     {"source_range", {m.srcLo, m.srcHi}},
                     {"voxels", m.voxels}});
  j["robust_percentiles"] = {o.bands.lowPercentile, o.bands.highPercentile};
  auto& seg = j["segmentation"];
  seg["classes"] = o.segmentation.classes;
  seg["bias"] = biasMethodName(o.bias);
  seg["mean"] = r.segmentation.mean;
  seg["sd"] = r.segmentation.sd;
  seg["prior"] = r.segmentation.prior;
  double vox = r.mask.voxelVolumeMm3() / 1000.0;
  std::vector<double> ml;
  for (const auto& p : r.segmentation.pve) {
    double s = 0;
    for (float x : p.v) s += x;
    ml.push_back(s * vox);
  }
  seg["pve_volume_ml"] = ml;
  std::int64_t n = 0;
  for (auto m : r.mask.v) n += m;
  j["brain_volume_ml"] = double(n) * vox;
  if (r.extraction) {
    const auto& e = *r.extraction;
    j["extraction"] = {{"f", o.extraction.fractionalThreshold}, {"t2", e.t2}, {"t98", e.t98}, {"t", e.t},
                       {"tm", e.tm}, {"radius_mm", e.radiusMm}, {"passes", e.passes},
                       {"self_intersecting", e.selfIntersecting}};
  }
  auto& t = j["stage_seconds"];
  for (const auto& s : r.times) t[s.stage] = s.seconds;
  return j.dump(2) + "\n";
}

}  // namespace ll::mri
