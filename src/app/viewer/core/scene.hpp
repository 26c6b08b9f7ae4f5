#pragma once
// What the viewer shows: the volume, its transfer function and the histogram under the TF editor.
// PATH may be a volume file, a DICOM folder, or the output folder of `layerlens mri`
// (layers.nii.gz + layers.json: the layered volume and its bands).
#include <filesystem>
#include <memory>
#include <string>

#include "core/volume.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::app {

struct Scene {
  std::shared_ptr<const Volume> volume;
  TransferFunction tf;
  Histogram histogram;        // over the volume's value range, for the TF editor
  std::filesystem::path source;
  bool layered = false;       // a `layerlens mri` folder
  bool labelSampling = false; // label-aware sampling (layered volumes: disjoint bands)
  int initialLayer = 0;       // band shown in the lens at start (the innermost)
  std::string tfOrigin;       // where tf came from ("preset ct-head", "layers.json", "automatic")
};

// tfSpec: a preset name or a JSON path. Empty: a layered folder's layers.json names its preset
// (mri-layers); a CT in Hounsfield units gets ct-head; anything else autoTransferFunction().
// Throws ll::InputError on unreadable input.
Scene loadScene(const std::filesystem::path& path, const std::string& tfSpec);

// True when `dir` looks like a `layerlens mri` output folder.
bool isLayeredFolder(const std::filesystem::path& dir);

}  // namespace ll::app
