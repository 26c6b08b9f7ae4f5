#pragma once
// What the viewer shows: the resolved input (scene::resolveInput, the same resolver, TF default
// and view default as every `layerlens` command), plus the histogram under the TF editor.
#include <filesystem>
#include <memory>
#include <string>

#include "app/controller/view_state.hpp"
#include "core/volume.hpp"
#include "io/volume_io.hpp"
#include "scene/input.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::app {

struct Scene {
  std::shared_ptr<const Volume> volume;
  TransferFunction tf;
  Histogram histogram;        // over the volume's value range, for the TF editor
  std::filesystem::path source;
  bool layered = false;       // a `layerlens mri` folder or layers.nii.gz with layers.json
  scene::Modality modality = scene::Modality::Unknown;  // CT gets the HU window presets
  bool labelSampling = false; // label-aware sampling (layered volumes: disjoint bands)
  int initialLayer = 0;       // band shown in the lens at start (the innermost)
  std::string tfOrigin;       // where tf came from ("preset ct-head", "preset mri-layers (layers.json)", "automatic")
  std::string why;            // the resolver's sentence for the TF choice
  scene::DefaultView view;    // the start view (anterior, zoom 1.25)
  int frame = 0, frames = 1;  // the frame shown and the file's frame count (a slider when > 1)
  io::ReadOptions read;       // how it was read (a frame change re-reads with another frame)
  std::string tfSpec;         // --tf as given (kept across frame changes)
};

// tfSpec: "" (the input's default), "auto", a preset name or a TF file. Throws ll::InputError
// on unreadable input.
Scene loadScene(const std::filesystem::path& path, const std::string& tfSpec, const io::ReadOptions& read = {});

// The same input at another frame (a 4-D file); keeps the TF the user is editing out of it.
Scene reloadFrame(const Scene& scene, int frame);

// The orbit camera state that shows the default view (azimuth/elevation of the named view).
CameraState cameraFor(const scene::DefaultView& view);

}  // namespace ll::app
