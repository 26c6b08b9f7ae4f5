#include "bids/group.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bids/participant.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "report/figure_page.hpp"

namespace ll::bids {
namespace fs = std::filesystem;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string readText(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string optFixed(const std::optional<double>& v) { return v ? fixed(*v, 2) : "n/a"; }

const char* stateName(GroupRow::State s) {
  switch (s) {
    case GroupRow::State::Done:
      return "done";
    case GroupRow::State::Failed:
      return "failed";
    default:
      return "missing";
  }
}

// One line of a TSV cell: tabs and newlines would break the table.
std::string cell(std::string s) {
  for (char& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s.empty() ? "n/a" : s;
}

// The volumes a done scan's layered-volume sidecar records (mri/outputs.hpp layersJson).
void readVolumes(const fs::path& sidecar, GroupRow& row) {
  using nlohmann::json;
  json j;
  try {
    j = json::parse(readText(sidecar));
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number past double
    throw InputError(sidecar.string(), "", std::string("malformed JSON: ") + e.what());
  }
  const auto* seg = j.is_object() && j.contains("segmentation") ? &j["segmentation"] : nullptr;
  if (!seg || !seg->is_object() || !seg->contains("pve_volume_ml") || !(*seg)["pve_volume_ml"].is_array() ||
      (*seg)["pve_volume_ml"].size() != 3)
    throw InputError(sidecar.string(), "segmentation.pve_volume_ml",
                     "expected three volumes (CSF, GM, WM) in mL");
  const json& ml = (*seg)["pve_volume_ml"];
  for (const auto& v : ml)
    if (!v.is_number()) throw InputError(sidecar.string(), "segmentation.pve_volume_ml", "expected numbers");
  row.csfMl = ml[0].get<double>();
  row.gmMl = ml[1].get<double>();
  row.wmMl = ml[2].get<double>();
  row.tivMl = row.csfMl + row.gmMl + row.wmMl;
}

}  // namespace

std::vector<std::optional<double>> robustZ(const std::vector<double>& values) {
  const std::size_t n = values.size();
  std::vector<std::optional<double>> z(n);
  if (n < 3) return z;
  const double med = median(values);
  std::vector<double> dev(n);
  for (std::size_t i = 0; i < n; ++i) dev[i] = std::abs(values[i] - med);
  double scale = 1.4826 * median(dev);
  if (!(scale > 0)) {
    double mean = 0;
    for (double d : dev) mean += d;
    scale = 1.2533 * mean / double(n);
  }
  for (std::size_t i = 0; i < n; ++i) z[i] = scale > 0 ? (values[i] - med) / scale : 0.0;
  return z;
}

std::vector<GroupRow> collectGroup(const fs::path& outputDir, const std::vector<T1wScan>& scans) {
  const fs::path root = outputDir / kPipelineName;
  std::vector<GroupRow> rows;
  std::error_code ec;
  for (const T1wScan& scan : scans) {
    GroupRow row;
    row.scan = scan;
    const std::vector<OutputFile> outputs = scanOutputs(scan);
    auto missing = std::find_if(outputs.begin(), outputs.end(), [&](const OutputFile& f) {
      return !fs::is_regular_file(root / f.relPath, ec);
    });
    const fs::path err = errorRecord(root, scan);
    if (fs::is_regular_file(err, ec)) {
      row.state = GroupRow::State::Failed;
      row.message = readText(err);
      while (!row.message.empty() && (row.message.back() == '\n' || row.message.back() == '\r'))
        row.message.pop_back();
    } else if (missing != outputs.end()) {
      row.message = "not run: " + missing->relPath + " is missing";
    } else {
      auto sidecar = std::find_if(outputs.begin(), outputs.end(),
                                  [](const OutputFile& f) { return f.kind == "layers.json"; });
      try {
        readVolumes(root / sidecar->relPath, row);
        row.state = GroupRow::State::Done;
      } catch (const InputError& e) {
        row.state = GroupRow::State::Failed;
        row.message = e.what();
      }
    }
    rows.push_back(std::move(row));
  }
  // z-scores over the scans that are done.
  std::vector<std::size_t> done;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].state == GroupRow::State::Done) done.push_back(i);
  struct Measure {
    const char* name;
    double GroupRow::*value;
    std::optional<double> GroupRow::*z;
  };
  const Measure measures[] = {{"CSF", &GroupRow::csfMl, &GroupRow::zCsf},
                              {"GM", &GroupRow::gmMl, &GroupRow::zGm},
                              {"WM", &GroupRow::wmMl, &GroupRow::zWm},
                              {"TIV", &GroupRow::tivMl, &GroupRow::zTiv}};
  for (const Measure& m : measures) {
    std::vector<double> v;
    for (std::size_t i : done) v.push_back(rows[i].*m.value);
    const std::vector<std::optional<double>> z = robustZ(v);
    for (std::size_t k = 0; k < done.size(); ++k) {
      GroupRow& r = rows[done[k]];
      r.*m.z = z[k];
      if (z[k] && std::abs(*z[k]) > kOutlierZ) r.outliers.push_back(m.name);
    }
  }
  return rows;
}

std::string groupTsv(const std::vector<GroupRow>& rows) {
  std::string t =
      "participant_id\tsession_id\tscan\tstatus\tcsf_ml\tgm_ml\twm_ml\ttiv_ml\tcsf_z\tgm_z\twm_z\ttiv_"
      "z\toutlier\tmessage\n";
  for (const GroupRow& r : rows) {
    const bool done = r.state == GroupRow::State::Done;
    std::string outliers;
    for (const auto& o : r.outliers) outliers += (outliers.empty() ? "" : ",") + o;
    const std::string ses = r.scan.session();
    t += "sub-" + r.scan.subject() + "\t" + (ses.empty() ? "n/a" : "ses-" + ses) + "\t" +
         cell(r.scan.relPath) + "\t" + stateName(r.state) + "\t" + (done ? fixed(r.csfMl, 2) : "n/a") + "\t" +
         (done ? fixed(r.gmMl, 2) : "n/a") + "\t" + (done ? fixed(r.wmMl, 2) : "n/a") + "\t" +
         (done ? fixed(r.tivMl, 2) : "n/a") + "\t" + optFixed(r.zCsf) + "\t" + optFixed(r.zGm) + "\t" +
         optFixed(r.zWm) + "\t" + optFixed(r.zTiv) + "\t" + cell(outliers) + "\t" + cell(r.message) + "\n";
  }
  return t;
}

std::vector<GroupRow> runGroup(const fs::path& bidsRoot, const fs::path& outputDir,
                               const std::vector<T1wScan>& scans, const Sinks& sinks) {
  const fs::path root = outputDir / kPipelineName;
  std::vector<GroupRow> rows = collectGroup(outputDir, scans);
  const std::string tsv = groupTsv(rows);
  writeAtomically(root / "group_volumes.tsv", [&](const fs::path& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f << tsv;
    if (!f) throw Error(ErrorKind::Io, "cannot write " + tmp.string());
  });

  report::FigurePage page;
  page.title = "LayerLens group report";
  page.heading = "LayerLens group report";
  int nDone = 0, nFailed = 0, nMissing = 0, nOutliers = 0;
  for (const auto& r : rows) {
    nDone += r.state == GroupRow::State::Done;
    nFailed += r.state == GroupRow::State::Failed;
    nMissing += r.state == GroupRow::State::Missing;
    nOutliers += !r.outliers.empty();
  }
  page.lines = {
      "Dataset: " + fs::absolute(bidsRoot).lexically_normal().string(),
      std::to_string(rows.size()) + " T1w scans: " + std::to_string(nDone) + " done, " +
          std::to_string(nFailed) + " failed, " + std::to_string(nMissing) + " not run; " +
          std::to_string(nOutliers) + " with outliers",
      "Volumes in mL from the partial volumes; TIV = CSF + GM + WM (the brain mask). Outlier: robust z "
      "(median, 1.4826 MAD) beyond " +
          fixed(kOutlierZ, 1) + " among the scans done."};
  page.table.header = {"scan",  "status", "CSF mL", "GM mL", "WM mL",   "TIV mL",
                       "z CSF", "z GM",   "z WM",   "z TIV", "outlier", "message"};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const GroupRow& r = rows[i];
    const bool done = r.state == GroupRow::State::Done;
    std::string outliers;
    for (const auto& o : r.outliers) outliers += (outliers.empty() ? "" : ", ") + o;
    page.table.rows.push_back({r.scan.relPath, stateName(r.state), done ? fixed(r.csfMl, 1) : "",
                               done ? fixed(r.gmMl, 1) : "", done ? fixed(r.wmMl, 1) : "",
                               done ? fixed(r.tivMl, 1) : "", done ? optFixed(r.zCsf) : "",
                               done ? optFixed(r.zGm) : "", done ? optFixed(r.zWm) : "",
                               done ? optFixed(r.zTiv) : "", outliers, r.message});
    if (!done || !r.outliers.empty()) page.table.marked.push_back(i);
    if (done) {
      const auto outputs = scanOutputs(r.scan);
      auto qc =
          std::find_if(outputs.begin(), outputs.end(), [](const OutputFile& f) { return f.kind == "qc"; });
      page.figures.push_back(
          {qc->relPath, r.scan.relPath + (outliers.empty() ? "" : " (outlier: " + outliers + ")")});
    }
  }
  report::writeFigurePage(page, root / "group_report.html");
  sinks.info(std::to_string(nDone) + " done, " + std::to_string(nFailed) + " failed, " +
             std::to_string(nMissing) + " not run; " + (root / "group_report.html").string());
  for (const auto& r : rows)
    if (r.state != GroupRow::State::Done)
      sinks.warn(r.scan.relPath + ": " + stateName(r.state) + ": " + r.message);
  return rows;
}

}  // namespace ll::bids
