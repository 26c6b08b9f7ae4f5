#include "scene/input.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "transfer/auto_tf.hpp"
#include "transfer/tf_io.hpp"

namespace ll::scene {

namespace fs = std::filesystem;

const char* inputKindName(InputKind k) {
  switch (k) {
    case InputKind::VolumeFile: return "file";
    case InputKind::DicomFolder: return "dicom-folder";
    case InputKind::LayersFolder: return "mri-folder";
    case InputKind::LayersFile: return "layers-file";
  }
  return "?";
}

const char* modalityName(Modality m) {
  switch (m) {
    case Modality::Layered: return "layered";
    case Modality::Ct: return "ct";
    case Modality::MriT1: return "mri-t1";
    case Modality::Mri: return "mri";
    case Modality::Unknown: return "unknown";
  }
  return "?";
}

bool isLayersFolder(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && (fs::exists(dir / "layers.nii.gz", ec) || fs::exists(dir / "layers.json", ec));
}

std::string InputVolume::frameNote() const {
  if (frames <= 1) return {};
  return source.string() + " holds " + std::to_string(frames) + " frames; showing frame " + std::to_string(frame) +
         " (--frame 0.." + std::to_string(frames - 1) + ")";
}

InputVolume readInput(const fs::path& path, const io::ReadOptions& options) {
  InputVolume in;
  in.source = path;
  in.volumePath = path;
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw InputError(path.string(), "path",
                     "expected an existing volume file, DICOM folder or `layerlens mri` folder; there is none");
  if (options.frame < 0) throw InputError(path.string(), "--frame", "expected a frame index >= 0");
  if (isLayersFolder(path)) {
    in.kind = InputKind::LayersFolder;
    in.layers = mri::findLayersJson(path);
    if (!in.layers) {  // an older folder without the sidecar: the layered volume, the default bands
      in.layers = LayersInfo{};
      in.layers->json = path / "layers.nii.gz";
      in.layers->volume = path / "layers.nii.gz";
      in.layers->labels = path / "seg.nii.gz";
    }
    in.volumePath = in.layers->volume;
    if (!fs::exists(in.volumePath, ec))
      throw InputError(path.string(), in.volumePath.filename().string(),
                       "expected the layered volume of a `layerlens mri` folder");
  } else if (fs::is_directory(path, ec)) {
    in.kind = InputKind::DicomFolder;
  } else if ((in.layers = mri::findLayersJson(path))) {
    in.kind = InputKind::LayersFile;  // layers.nii.gz given directly, its layers.json beside it
  }
  if (in.layers && !in.layers->labels.empty() && fs::exists(in.layers->labels, ec)) in.labelsPath = in.layers->labels;
  auto vol = std::make_shared<Volume>(io::readVolume(in.volumePath, options));
  if (vol->empty()) throw InputError(in.volumePath.string(), "dims", "expected a non-empty volume");
  in.frame = options.frame;
  if (auto it = vol->meta().find("frames"); it != vol->meta().end()) {
    try {
      in.frames = std::max(1, std::stoi(it->second));
    } catch (const std::exception&) {
      in.frames = 1;
    }
  }
  // Readers that know frames refuse a frame past the count themselves; a 3-D file has frame 0 only.
  if (options.frame >= in.frames)
    throw InputError(in.volumePath.string(), "--frame",
                     "expected a frame in 0.." + std::to_string(in.frames - 1) + " (the file holds " +
                         std::to_string(in.frames) + (in.frames == 1 ? " frame" : " frames") + "), got " +
                         std::to_string(options.frame));
  in.volume = std::move(vol);
  return in;
}

TransferFunction fitTransferFunctionToBands(const TransferFunction& preset, const mri::BandSet& bands) {
  TransferFunction tf = preset;
  for (Band& b : tf.bands)
    for (const mri::Band& m : bands.bands) {
      if (m.name != b.name) continue;
      Trapezoid& t = b.shape;
      const float lo = float(m.lo), hi = float(m.hi), b0 = t.b0, w = t.b3 - t.b0;
      const float scale = w > 0 ? (hi - lo) / w : 0.f;
      auto move = [&](float x) { return lo + (x - b0) * scale; };
      t.b1 = move(t.b1);
      t.b2 = move(t.b2);
      t.b0 = lo;
      t.b3 = hi;
    }
  return tf;
}

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::string metaOf(const Volume& v, const char* key) {
  auto it = v.meta().find(key);
  return it == v.meta().end() ? std::string() : it->second;
}

// "t1" as a token (chris_t1_head, sub-01_T1w, T1_MPRAGE; not "t10" or "pt1"), or a T1 sequence name.
bool saysT1(const std::string& text) {
  const std::string s = lower(text);
  for (std::size_t p = s.find("t1"); p != std::string::npos; p = s.find("t1", p + 1)) {
    const bool before = p == 0 || !std::isalnum(static_cast<unsigned char>(s[p - 1]));
    const bool after = p + 2 >= s.size() || !std::isdigit(static_cast<unsigned char>(s[p + 2]));
    if (before && after) return true;
  }
  for (const char* seq : {"mprage", "spgr", "bravo", "mp2rage"})
    if (s.find(seq) != std::string::npos) return true;
  return false;
}

std::string formatWord(const Volume& v) {
  const std::string f = metaOf(v, "format");
  if (f == "dicom") return "DICOM Modality";
  if (f == "inv3") return "the InVesalius project's modality";
  return "the file's modality";
}

std::string rangeText(const ValueRange& r) {
  std::ostringstream s;
  s << r.min << ".." << r.max;
  return s.str();
}

// The layered TF: the preset layers.json names, its bands moved onto the ranges the folder
// records (`layerlens mri --csf/--gm/--wm` may have changed them). Ramps keep the preset's width
// where the band is wide enough (a quarter of the band at most).
TransferFunction layeredTf(const LayersInfo& layers) {
  return fitTransferFunctionToBands(loadTransferFunction(layers.tfPreset), layers.bands);
}

}  // namespace

Modality detectModality(const Volume& v, const LayersInfo* layers, const std::string& nameHint, std::string* evidence) {
  auto say = [&](const std::string& s) {
    if (evidence) *evidence = s;
  };
  if (layers) {
    say(layers->json.filename().string() + " of a `layerlens mri` output");
    return Modality::Layered;
  }
  const std::string modality = metaOf(v, "modality");
  const std::string description = metaOf(v, "series_description") + " " + metaOf(v, "description");
  if (modality == "CT") {
    say(formatWord(v) + " is CT");
    return Modality::Ct;
  }
  const ValueRange r = v.valueRange();
  if (modality.empty() && r.min <= -900 && r.min >= -3100 && r.max >= 1000) {
    say("the values (" + rangeText(r) + ") are Hounsfield units: air near -1000, bone above 1000");
    return Modality::Ct;
  }
  const bool mr = modality == "MR";
  if (saysT1(description)) {
    say("the description '" + description.substr(description.find_first_not_of(' ')) + "' names a T1 sequence");
    return Modality::MriT1;
  }
  if ((mr || modality.empty()) && r.min >= 0 && saysT1(nameHint)) {
    say("the name '" + nameHint + "' says T1");
    return Modality::MriT1;
  }
  if (mr) {
    say(formatWord(v) + " is MR, but nothing says T1");
    return Modality::Mri;
  }
  say(modality.empty() ? "no modality in the file, the values (" + rangeText(r) + ") are not Hounsfield units, the name does not say T1"
                       : formatWord(v) + " is " + modality);
  return Modality::Unknown;
}

TfChoice chooseTransferFunction(const Volume& volume, const std::string& tfSpec, const LayersInfo* layers,
                                const std::string& nameHint) {
  TfChoice c;
  std::string evidence;
  c.modality = detectModality(volume, layers, nameHint, &evidence);
  if (tfSpec == "auto") {
    c.tf = autoTransferFunction(volume);
    c.origin = "automatic";
    c.why = "--tf auto: the automatic TF from the histogram";
  } else if (!tfSpec.empty()) {
    c.tf = loadTransferFunction(tfSpec);
    c.origin = (tfSpec.find('/') != std::string::npos || tfSpec.find('.') != std::string::npos) ? "file " + tfSpec
                                                                                                  : "preset " + tfSpec;
    c.why = "--tf " + tfSpec + " (given)";
  } else {
    switch (c.modality) {
      case Modality::Layered: {
        c.tf = layeredTf(*layers);
        c.origin = "preset " + layers->tfPreset + " (layers.json)";
        std::string names;
        for (const auto& b : layers->bands.bands) names += (names.empty() ? "" : ", ") + b.name;
        c.why = "a layered volume: " + evidence + " names preset " + layers->tfPreset +
                (names.empty() ? std::string() : " and the bands " + names);
        break;
      }
      case Modality::Ct:
        c.tf = loadTransferFunction("ct-head");
        c.origin = "preset ct-head";
        c.why = "a CT: " + evidence;
        break;
      case Modality::MriT1:
        c.tf = loadTransferFunction("mri-t1");
        c.origin = "preset mri-t1";
        c.why = "a T1-weighted MRI: " + evidence;
        break;
      default:
        c.tf = autoTransferFunction(volume);
        c.origin = "automatic";
        c.why = "the automatic TF from the histogram: " + evidence;
        break;
    }
  }
  c.tf = resolveUnits(c.tf, volume);
  validateTransferFunction(c.tf, c.origin);
  return c;
}

ResolvedInput resolveInput(const fs::path& path, const io::ReadOptions& options, const std::string& tfSpec) {
  ResolvedInput r;
  // A bad --tf fails before the (slow) volume read.
  if (!tfSpec.empty() && tfSpec != "auto") (void)loadTransferFunction(tfSpec);
  static_cast<InputVolume&>(r) = readInput(path, options);
  fs::path name = r.kind == InputKind::LayersFolder ? r.source : r.volumePath;
  if (name.filename().empty()) name = name.parent_path();  // "dir/"
  TfChoice c = chooseTransferFunction(*r.volume, tfSpec, r.layers ? &*r.layers : nullptr, name.filename().string());
  r.tf = std::move(c.tf);
  r.tfOrigin = std::move(c.origin);
  r.why = std::move(c.why);
  r.modality = c.modality;
  r.layered = r.layers.has_value();
  if (r.layers && !r.layers->bands.bands.empty())
    for (const auto& b : r.layers->bands.bands) r.bandNames.push_back(b.name);
  else
    for (const auto& b : r.tf.bands) r.bandNames.push_back(b.name);
  r.labelSampling = r.tf.mode == TfMode::Disjoint;
  r.initialLayer = r.tf.bands.empty() ? 0 : int(r.tf.bands.size()) - 1;
  return r;
}

std::shared_ptr<const Volume> readLabels(const InputVolume& input, const io::ReadOptions& options) {
  if (input.labelsPath.empty()) return nullptr;
  io::ReadOptions o = options;
  o.frame = 0;
  return std::make_shared<const Volume>(io::readVolume(input.labelsPath, o));
}

}  // namespace ll::scene
