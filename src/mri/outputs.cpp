#include "mri/outputs.hpp"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "mri/qc_image.hpp"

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

std::vector<std::filesystem::path> writePipelineOutputs(const std::filesystem::path& dir, const PipelineResult& r,
                                                        const Volume& input, const PipelineOptions& o,
                                                        const std::string& inputPath, bool qc, const OutputWriters& w,
                                                        const Sinks& sinks) {
  LL_CHECK(w.volume && w.image);
  std::filesystem::create_directories(dir);
  sinks.report("write", 0.0);
  std::vector<std::filesystem::path> written;
  auto vols = pipelineVolumes(r, input, o.segmentation.classes);
  for (std::size_t i = 0; i < vols.size(); ++i) {
    w.volume(vols[i].volume, dir / vols[i].file);
    written.push_back(dir / vols[i].file);
    sinks.report("write", double(i + 1) / double(vols.size() + 2));
  }
  const std::string json = layersJson(r, o, inputPath);
  writeAtomically(dir / "layers.json", [&](const std::filesystem::path& tmp) {
    std::ofstream f(tmp);
    f << json;
    if (!f) throw Error(ErrorKind::Io, "cannot write " + tmp.string());
  });
  written.push_back(dir / "layers.json");
  if (qc) {
    w.image(makeQcImage(r.biasCorrected, r.mask, r.segmentation.labels, input.worldFromVoxel()), dir / "qc.png");
    written.push_back(dir / "qc.png");
  }
  sinks.report("write", 1.0);
  return written;
}

std::string timingSummary(const PipelineResult& r) {
  double total = 0;
  std::string stages;
  char b[96];
  for (const auto& s : r.times) {
    total += s.seconds;
    std::snprintf(b, sizeof b, " %.2f s;", s.seconds);
    stages += " " + s.stage + b;
  }
  std::snprintf(b, sizeof b, "done in %.2f s:", total);
  return b + stages;
}

namespace {

using nlohmann::json;

const json& member(const json& j, const char* key, const std::string& file, const std::string& field) {
  if (!j.contains(key)) throw InputError(file, field + key, "missing");
  return j[key];
}

std::string stringAt(const json& j, const std::string& file, const std::string& field) {
  if (!j.is_string()) throw InputError(file, field, std::string("expected a string, got ") + j.type_name());
  return j.get<std::string>();
}

double numberAt(const json& j, const std::string& file, const std::string& field, double lo, double hi) {
  if (!j.is_number()) throw InputError(file, field, std::string("expected a number, got ") + j.type_name());
  const double v = j.get<double>();
  if (!(v >= lo && v <= hi))
    throw InputError(file, field, "expected a number in [" + std::to_string(int(lo)) + ", " + std::to_string(int(hi)) + "]");
  return v;
}

}  // namespace

LayersInfo parseLayersJson(const std::string& text, const std::filesystem::path& path) {
  const std::string file = path.string();
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range (406) for a number past double's range
    throw InputError(file, "", std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(file, "", std::string("expected a JSON object, got ") + j.type_name());
  const std::string format = stringAt(member(j, "format", file, ""), file, "format");
  if (format != "layerlens-layers/1")
    throw InputError(file, "format", "expected \"layerlens-layers/1\", got \"" + format + "\"");
  LayersInfo info;
  info.json = path;
  const std::filesystem::path dir = path.parent_path();
  info.volume = dir / stringAt(member(j, "volume", file, ""), file, "volume");
  if (j.contains("labels")) info.labels = dir / stringAt(j["labels"], file, "labels");
  if (j.contains("tf_preset")) info.tfPreset = stringAt(j["tf_preset"], file, "tf_preset");
  const json& bands = member(j, "bands", file, "");
  if (!bands.is_array() || bands.empty()) throw InputError(file, "bands", "expected a non-empty array of bands");
  info.bands.bands.clear();
  for (std::size_t i = 0; i < bands.size(); ++i) {
    const std::string f = "bands[" + std::to_string(i) + "].";
    const json& b = bands[i];
    if (!b.is_object()) throw InputError(file, f, std::string("expected an object, got ") + b.type_name());
    Band band;
    band.name = stringAt(member(b, "name", file, f), file, f + "name");
    band.label = std::uint8_t(numberAt(member(b, "label", file, f), file, f + "label", 1, 255));
    const json& range = member(b, "range", file, f);
    if (!range.is_array() || range.size() != 2) throw InputError(file, f + "range", "expected [lo, hi]");
    band.lo = std::uint16_t(numberAt(range[0], file, f + "range[0]", 0, 65535));
    band.hi = std::uint16_t(numberAt(range[1], file, f + "range[1]", 0, 65535));
    info.bands.bands.push_back(std::move(band));
  }
  try {
    info.bands.validate();
  } catch (const InputError& e) {
    std::string why = e.what();  // "bands: ..." from BandSet::validate
    if (why.rfind("bands: ", 0) == 0) why.erase(0, 7);
    throw InputError(file, "bands", why);
  }
  return info;
}

std::optional<LayersInfo> findLayersJson(const std::filesystem::path& path) {
  std::error_code ec;
  const bool folder = std::filesystem::is_directory(path, ec);
  const std::filesystem::path json = folder ? path / "layers.json" : path.parent_path() / "layers.json";
  if (!std::filesystem::is_regular_file(json, ec)) return std::nullopt;
  std::ifstream f(json, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  if (!f) throw InputError(json.string(), "", "cannot read the file");
  LayersInfo info = parseLayersJson(ss.str(), json);
  // A layers.json beside a file describes that file only when it names it (a folder of several
  // volumes may hold one layered volume and others).
  if (!folder && !std::filesystem::equivalent(info.volume, path, ec)) return std::nullopt;
  return info;
}

}  // namespace ll::mri
