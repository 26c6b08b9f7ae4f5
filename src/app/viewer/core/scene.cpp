#include "app/viewer/core/scene.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/volume_io.hpp"
#include "transfer/auto_tf.hpp"
#include "transfer/tf_io.hpp"

namespace ll::app {

bool isLayeredFolder(const std::filesystem::path& dir) {
  return std::filesystem::is_directory(dir) && std::filesystem::exists(dir / "layers.nii.gz");
}

namespace {

// The TF preset a `layerlens mri` folder asks for (layers.json "tf_preset"), "mri-layers" if none.
std::string layeredPreset(const std::filesystem::path& dir) {
  const auto j = dir / "layers.json";
  if (!std::filesystem::exists(j)) return "mri-layers";
  std::ifstream in(j);
  nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  if (doc.is_discarded() || !doc.is_object())
    throw InputError(j.string(), "", "expected a JSON object (the layers sidecar of `layerlens mri`)");
  if (doc.contains("tf_preset")) {
    if (!doc["tf_preset"].is_string()) throw InputError(j.string(), "tf_preset", "expected a string");
    return doc["tf_preset"].get<std::string>();
  }
  return "mri-layers";
}

// Hounsfield units: air near -1000 and bone well above 1000.
bool looksLikeCt(const Volume& v) {
  auto it = v.meta().find("modality");
  if (it != v.meta().end() && it->second == "CT") return true;
  ValueRange r = v.valueRange();
  return r.min <= -900 && r.min >= -3100 && r.max >= 1000;
}

}  // namespace

Scene loadScene(const std::filesystem::path& path, const std::string& tfSpec) {
  Scene s;
  s.source = path;
  if (!std::filesystem::exists(path)) throw InputError(path.string(), "", "no such file or folder");
  std::filesystem::path volumePath = path;
  if (isLayeredFolder(path)) {
    s.layered = true;
    volumePath = path / "layers.nii.gz";
  }
  auto vol = std::make_shared<Volume>(io::readVolume(volumePath));
  s.histogram = vol->histogram(256);
  if (!tfSpec.empty()) {
    s.tf = loadTransferFunction(tfSpec);
    s.tfOrigin = tfSpec;
  } else if (s.layered) {
    std::string preset = layeredPreset(path);
    s.tf = loadTransferFunction(preset);
    s.tfOrigin = "preset " + preset + " (layers.json)";
  } else if (looksLikeCt(*vol)) {
    s.tf = loadTransferFunction("ct-head");
    s.tfOrigin = "preset ct-head (CT in HU)";
  } else {
    s.tf = autoTransferFunction(*vol);
    s.tfOrigin = "automatic (histogram)";
  }
  s.tf = resolveUnits(s.tf, *vol);
  validateTransferFunction(s.tf, s.tfOrigin);
  s.labelSampling = s.layered || s.tf.mode == TfMode::Disjoint;
  s.initialLayer = s.tf.bands.empty() ? 0 : int(s.tf.bands.size()) - 1;
  s.volume = vol;
  return s;
}

}  // namespace ll::app
