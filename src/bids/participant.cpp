#include "bids/participant.hpp"

#include <fstream>
#include <set>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "io/png.hpp"
#include "io/volume_io.hpp"
#include "mri/grid.hpp"
#include "mri/input_check.hpp"
#include "mri/outputs.hpp"
#include "mri/pipeline.hpp"
#include "mri/qc_image.hpp"
#include "scene/input.hpp"

namespace ll::bids {
namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

// `layerlens mri`'s file (mri/outputs.hpp pipelineVolumes) -> the BIDS derivative it becomes.
struct Mapping {
  const char* mriFile;
  const char* kind;
  const char* label;
  const char* desc;
  const char* suffix;
};
constexpr Mapping kMappings[] = {
    {"brain_mask.nii.gz", "brain_mask", "", "brain", "mask"},
    {"biascorr.nii.gz", "preproc", "", "preproc", "T1w"},
    {"seg.nii.gz", "dseg", "", "", "dseg"},
    {"pve_csf.nii.gz", "probseg_csf", "CSF", "", "probseg"},
    {"pve_gm.nii.gz", "probseg_gm", "GM", "", "probseg"},
    {"pve_wm.nii.gz", "probseg_wm", "WM", "", "probseg"},
    {"layers.nii.gz", "layers", "", "layers", "T1w"},
};

fs::path anatDir(const T1wScan& s) {
  fs::path d = "sub-" + s.subject();
  if (!s.session().empty()) d /= "ses-" + s.session();
  return d / "anat";
}

std::string imageName(const T1wScan& s, const Mapping& m) {
  return derivativeName(s.entities, m.label, m.desc, m.suffix, ".nii.gz");
}

std::string sidecarName(const std::string& image) { return image.substr(0, image.size() - 7) + ".json"; }

fs::path qcPath(const T1wScan& s) {
  return fs::path("sub-" + s.subject()) / "figures" / derivativeName(s.entities, "", "qc", "T1w", ".png");
}

void writeText(const fs::path& path, const std::string& text) {
  writeAtomically(path, [&](const fs::path& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f) throw Error(ErrorKind::Io, "cannot write " + tmp.string());
  });
}

std::string readText(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// "bids:raw:sub-01/anat/sub-01_T1w.nii.gz": a BIDS URI into the dataset that
// dataset_description.json's DatasetLinks names "raw".
std::string rawUri(const T1wScan& s) { return "bids:raw:" + s.relPath; }

// The sidecar of one derivative image (BIDS: Sources; Type for masks; the segmentation's
// sidecar names its look-up table).
std::string sidecarText(const T1wScan& s, const Mapping& m, const mri::PipelineResult& r,
                        const mri::PipelineOptions& o, const ParticipantOptions& po) {
  ordered_json j;
  const std::string kind = m.kind;
  if (kind == "brain_mask") {
    j["Type"] = "Brain";
  } else if (kind == "preproc") {
    j["SkullStripped"] = false;
    switch (o.bias) {
      case mri::BiasMethod::None: j["Description"] = "T1w without bias correction"; break;
      case mri::BiasMethod::N4: j["Description"] = "T1w divided by its N4 bias field"; break;
      case mri::BiasMethod::InLoop: j["Description"] = "T1w divided by the bias field of the segmentation"; break;
      case mri::BiasMethod::Both: j["Description"] = "T1w divided by its N4 bias field and the segmentation's"; break;
    }
  } else if (kind == "dseg") {
    j["Description"] = "Tissue classes (dseg.tsv): 1 CSF, 2 GM, 3 WM";
  } else if (kind.rfind("probseg", 0) == 0) {
    j["Description"] = std::string("Partial volume fraction of ") + m.label;
  } else {
    // The layered volume: layers.json's fields (mri/outputs.hpp), pointing at this file and the dseg.
    j = ordered_json::parse(mri::layersJson(r, o, s.relPath));
    j["volume"] = imageName(s, m);
    j["labels"] = derivativeName(s.entities, "", "", "dseg", ".nii.gz");
    j["source"] = rawUri(s);
    j["Description"] = "T1w intensities of each tissue mapped into its own 12-bit band (layerlens mri)";
    j["GeneratedBy"] = {{{"Name", kPipelineName}, {"Version", kVersion}}};
    j["Options"] = {
        {"frac", po.frac}, {"bias", mri::biasMethodName(o.bias)}, {"classes", o.segmentation.classes}};
  }
  j["Sources"] = {rawUri(s)};
  return j.dump(2) + "\n";
}

bool present(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

// The temporaries a killed run left in this scan's folders (core/atomic_file.hpp): a rerun that
// skips complete files (--skip-existing) writes nothing there that would clear them.
void removeTemporaries(const fs::path& root, const T1wScan& scan) {
  std::set<fs::path> dirs{errorRecord(root, scan).parent_path()};
  for (const auto& o : scanOutputs(scan)) dirs.insert((root / o.relPath).parent_path());
  for (const auto& d : dirs) removeStaleTemporaries(d);
}

// Files every participant job writes at the root: identical content, written atomically, so
// parallel jobs may race on them harmlessly.
void writeRootFiles(const fs::path& bidsRoot, const fs::path& root) {
  writeText(root / "dataset_description.json", derivativeDescription(bidsRoot));
  writeText(root / "dseg.tsv", dsegTsv());
  // Not BIDS: the QC pictures, the job logs and the group report.
  writeText(root / ".bidsignore", "figures/\nlogs/\ngroup_report.html\ngroup_volumes.tsv\n");
}

void runScan(const T1wScan& scan, const fs::path& root, const ParticipantOptions& po, const Sinks& sinks) {
  auto wanted = [&](const std::string& rel) { return !po.skipExisting || !present(root / rel); };

  mri::PipelineOptions o;
  o.threads = po.threads;
  o.extraction.fractionalThreshold = po.frac;
  o.bias = po.bias;
  o.memoryCap = po.memoryCap;
  io::ReadOptions ro;
  ro.memoryCap = po.memoryCap;
  // Read as `layerlens mri` does, so that the derivatives are its outputs voxel for voxel.
  const scene::InputVolume in = scene::readInput(scan.path, ro);
  const Volume& input = *in.volume;
  mri::checkMriInput(input, scan.path.string(), sinks);
  const mri::PipelineResult r = mri::runPipeline(mri::toFloatGrid(input), input.worldFromVoxel(), o, sinks);
  sinks.report("write", 0.0);
  std::vector<mri::NamedVolume> vols = mri::pipelineVolumes(r, input, o.segmentation.classes);
  const fs::path dir = root / anatDir(scan);
  for (const Mapping& m : kMappings) {
    auto it = std::find_if(vols.begin(), vols.end(),
                           [&](const mri::NamedVolume& v) { return v.file == m.mriFile; });
    LL_CHECK(it != vols.end());
    const std::string name = imageName(scan, m);
    it->volume.meta()["description"] = std::string("layerlens bids ") + m.kind;
    if (wanted((anatDir(scan) / name).string())) io::writeVolume(it->volume, dir / name);
    if (wanted((anatDir(scan) / sidecarName(name)).string()))
      writeText(dir / sidecarName(name), sidecarText(scan, m, r, o, po));
  }
  if (wanted(qcPath(scan).string()))
    io::writePng(mri::makeQcImage(r.biasCorrected, r.mask, r.segmentation.labels, input.worldFromVoxel()),
                 root / qcPath(scan));
  sinks.report("write", 1.0);
  sinks.info(scan.relPath + ": " + mri::timingSummary(r));
}

}  // namespace

std::string derivativeName(const Entities& source, const std::string& label, const std::string& desc,
                           const std::string& suffix, const std::string& extension) {
  std::string s;
  for (const auto& [k, v] : source.pairs)
    if (k != "label" && k != "desc") s += (s.empty() ? "" : "_") + k + "-" + v;
  if (!label.empty()) s += "_label-" + label;
  if (!desc.empty()) s += "_desc-" + desc;
  return s + "_" + suffix + extension;
}

std::vector<OutputFile> scanOutputs(const T1wScan& scan) {
  std::vector<OutputFile> out;
  for (const Mapping& m : kMappings) {
    const std::string name = imageName(scan, m);
    out.push_back({(anatDir(scan) / name).string(), m.kind});
    out.push_back({(anatDir(scan) / sidecarName(name)).string(), std::string(m.kind) + ".json"});
  }
  out.push_back({qcPath(scan).string(), "qc"});
  return out;
}

fs::path errorRecord(const fs::path& derivRoot, const T1wScan& scan) {
  return derivRoot / "logs" /
         (derivativeName(scan.entities, "", "", scan.entities.suffix, "") + "_error.txt");
}

int ParticipantResult::failed() const {
  int n = 0;
  for (const auto& s : scans) n += s.state == ScanStatus::State::Failed;
  return n;
}

ParticipantResult runParticipants(const fs::path& bidsRoot, const fs::path& outputDir,
                                  const std::vector<T1wScan>& scans, const ParticipantOptions& po,
                                  const Sinks& sinks) {
  if (!(po.frac > 0 && po.frac < 1))
    throw InputError("", "--frac", "expected a fractional threshold in (0, 1)");
  const fs::path root = outputDir / kPipelineName;
  writeRootFiles(bidsRoot, root);
  ParticipantResult result;
  for (const T1wScan& scan : scans) {
    ScanStatus st{scan, ScanStatus::State::Done, "", true};
    const std::vector<OutputFile> outputs = scanOutputs(scan);
    const bool complete = std::all_of(outputs.begin(), outputs.end(),
                                      [&](const OutputFile& f) { return present(root / f.relPath); });
    std::error_code ec;
    removeTemporaries(root, scan);
    if (po.skipExisting && complete) {
      st.state = ScanStatus::State::Skipped;
      sinks.info(scan.relPath + ": derivatives present, skipped");
    } else {
      sinks.info(scan.relPath + ": layering");
      try {
        runScan(scan, root, po, sinks);
        fs::remove(errorRecord(root, scan), ec);
      } catch (const std::exception& e) {
        // One scan's failure is recorded for the group report; the other scans go on.
        const auto* err = dynamic_cast<const Error*>(&e);
        st.state = ScanStatus::State::Failed;
        st.message = e.what();
        st.inputError = err && err->kind() != ErrorKind::Internal;
        sinks.warn(scan.relPath + ": failed: " + st.message);
        writeText(errorRecord(root, scan), st.message + "\n");
      }
    }
    result.scans.push_back(std::move(st));
  }
  return result;
}

std::string derivativeDescription(const fs::path& bidsRoot) {
  ordered_json src;
  const fs::path srcDesc = bidsRoot / "dataset_description.json";
  try {
    src = ordered_json::parse(readText(srcDesc));
  } catch (const ordered_json::exception& e) {  // parse_error, and out_of_range for a number past double
    throw InputError(srcDesc.string(), "", std::string("malformed JSON: ") + e.what());
  }
  std::error_code ec;
  const fs::path abs = fs::absolute(bidsRoot, ec).lexically_normal();
  std::string url = "file://" + abs.string();
  if (!url.empty() && url.back() == '/') url.pop_back();
  ordered_json j;
  const std::string srcName = src.is_object() && src.contains("Name") && src["Name"].is_string()
                                  ? src["Name"].get<std::string>()
                                  : "";
  j["Name"] = "LayerLens tissue layers" + (srcName.empty() ? std::string() : " of " + srcName);
  j["BIDSVersion"] = "1.8.0";
  j["DatasetType"] = "derivative";
  j["GeneratedBy"] = {{{"Name", kPipelineName},
                       {"Version", kVersion},
                       {"Description",
                        "Brain extraction, N4 bias correction, CSF/GM/WM segmentation and the "
                        "layered 12-bit volume of each T1w scan (layerlens bids)"}}};
  ordered_json source = {{"URL", url}};
  if (src.is_object() && src.contains("DatasetDOI") && src["DatasetDOI"].is_string())
    source["DOI"] = src["DatasetDOI"];
  j["SourceDatasets"] = {source};
  j["DatasetLinks"] = {{"raw", url}};
  return j.dump(2) + "\n";
}

std::string dsegTsv() {
  // The QC picture's tints (mri/qc_image.cpp).
  return "index\tname\tabbreviation\tcolor\n"
         "1\tCerebrospinal fluid\tCSF\t#286eff\n"
         "2\tGray matter\tGM\t#28dc3c\n"
         "3\tWhite matter\tWM\t#ffe628\n";
}

}  // namespace ll::bids
