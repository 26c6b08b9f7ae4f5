#include "app/viewer/core/scene.hpp"

#include "core/error.hpp"
#include "io/volume_io.hpp"

namespace ll::app {

bool isLayeredFolder(const std::filesystem::path& dir) {
  return std::filesystem::is_directory(dir) && std::filesystem::exists(dir / "layers.nii.gz");
}

namespace {

// Until the transfer module's automatic TF exists: one soft band over the upper part of the range.
TransferFunction fallbackTf(const Volume& v) {
  ValueRange r = v.valueRange();
  float lo = float(r.min), span = float(r.max - r.min);
  TransferFunction tf;
  tf.name = "fallback";
  tf.bands.push_back({"tissue", Trapezoid{lo + 0.3f * span, lo + 0.4f * span, lo + span, lo + span, 0.9f, 0.8f, 0.7f,
                                          0.5f}});
  return tf;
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
  s.volume = vol;
  (void)tfSpec;
  s.tf = fallbackTf(*vol);
  s.tfOrigin = "fallback";
  return s;
}

}  // namespace ll::app
