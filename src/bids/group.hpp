#pragma once
// The group level of `layerlens bids`: every scan of the dataset with its state (done, failed
// with the participant job's message, or not run), its tissue volumes in mL and total
// intracranial volume, and robust z-scores that flag outliers. Written as
// OUTPUT_DIR/layerlens/group_volumes.tsv and group_report.html (the QC pictures and a table,
// through ll::report's page writer).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bids/dataset.hpp"
#include "core/progress.hpp"

namespace ll::bids {

// Modified z-scores (Iglewicz & Hoaglin 1993): (x - median) / (1.4826 MAD), MAD the median
// absolute deviation from the median; 1.4826 makes it the SD for normal data. When MAD is 0
// (more than half the values equal) the mean absolute deviation times 1.2533 stands in; when
// that is 0 too every score is 0. Fewer than 3 values: nullopt for all (no robust centre).
std::vector<std::optional<double>> robustZ(const std::vector<double>& values);

// |z| above this flags an outlier (Iglewicz & Hoaglin's recommendation).
inline constexpr double kOutlierZ = 3.5;

struct GroupRow {
  T1wScan scan;
  enum class State { Done, Failed, Missing } state = State::Missing;
  std::string message;                   // Failed: the participant job's error; Missing: what is missing
  double csfMl = 0, gmMl = 0, wmMl = 0;  // partial-volume sums
  double tivMl = 0;                      // CSF + GM + WM: the brain mask's volume
  std::optional<double> zCsf, zGm, zWm, zTiv;  // over the Done rows
  std::vector<std::string> outliers;           // measures with |z| > kOutlierZ ("GM", "TIV", ...)
};

// The rows for `scans` read from the derivatives under outputDir/layerlens (the layered
// volume's sidecar holds the volumes), with z-scores over the scans that are done.
std::vector<GroupRow> collectGroup(const std::filesystem::path& outputDir, const std::vector<T1wScan>& scans);

// group_volumes.tsv text: participant_id, session_id, scan, status, csf_ml, gm_ml, wm_ml,
// tiv_ml, the four z-scores, outlier (measures, comma-separated), message; "n/a" when empty.
std::string groupTsv(const std::vector<GroupRow>& rows);

// Collects the rows and writes group_volumes.tsv and group_report.html (atomically). Returns the rows.
std::vector<GroupRow> runGroup(const std::filesystem::path& bidsRoot, const std::filesystem::path& outputDir,
                               const std::vector<T1wScan>& scans, const Sinks& sinks = {});

}  // namespace ll::bids
