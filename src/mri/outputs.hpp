#pragma once
// What `layerlens mri` writes, as Volumes on the input's grid and geometry plus the JSON
// sidecar text. File names follow FSL (bet/fast): brain_mask, brain, seg (1 CSF, 2 GM, 3 WM),
// pve_csf/gm/wm (pve_0.. for other class counts), biascorr, and layers (+ layers.json).
//
// The folder is written here too; the file formats come in as writers (OutputWriters), since
// ll::mri does not link ll::io (DESIGN.md): the command passes io::writeVolume and io::writePng.
// layers.json is read back by parseLayersJson / findLayersJson, so its format lives in one file.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/progress.hpp"
#include "core/volume.hpp"
#include "mri/bands.hpp"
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

// Writers for the two kinds of output file; each must write atomically (io's writers do).
struct OutputWriters {
  std::function<void(const Volume&, const std::filesystem::path&)> volume;
  std::function<void(const Image&, const std::filesystem::path&)> image;
};

// Writes the whole set into `dir` (created when missing): pipelineVolumes(), layers.json and,
// when `qc`, qc.png (makeQcImage). Progress goes to sinks under the stage "write". Returns the
// paths written, in order.
std::vector<std::filesystem::path> writePipelineOutputs(const std::filesystem::path& dir, const PipelineResult& result,
                                                        const Volume& input, const PipelineOptions& options,
                                                        const std::string& inputPath, bool qc, const OutputWriters& writers,
                                                        const Sinks& sinks = {});

// One line for the log: "done in 14.70 s: extraction 3.10 s; ...".
std::string timingSummary(const PipelineResult& result);

// What layers.json says about a layered volume (the fields LayerLens reads back).
struct LayersInfo {
  std::filesystem::path json;          // the layers.json read
  std::filesystem::path volume;        // the layered volume it describes (beside the json)
  std::filesystem::path labels;        // its label map ("labels"; empty when the file names none)
  std::string tfPreset = "mri-layers"; // the transfer function that matches the bands
  BandSet bands;                       // names, labels and output ranges, in the file's order
};

// Parses layers.json text; `file` names it in errors (InputError naming the field). The volume
// and label paths are resolved against file's folder.
LayersInfo parseLayersJson(const std::string& text, const std::filesystem::path& file);

// The layers.json that describes `path`: <path>/layers.json for a folder (a `layerlens mri`
// output folder); for a file, the layers.json beside it whose "volume" names that file. nullopt
// when there is none. A layers.json that is there but malformed is an InputError.
std::optional<LayersInfo> findLayersJson(const std::filesystem::path& path);

}  // namespace ll::mri
