#pragma once
// The participant level of `layerlens bids`: the MRI pipeline (mri/pipeline.hpp) on each T1w
// scan, written as BIDS-Derivatives (BIDS 1.8, "Derivatives": common data types, imaging data
// types, anatomical segmentations) under OUTPUT_DIR/layerlens/. Per scan with prefix P
// (the source's entities, e.g. sub-01_ses-a_run-1):
//   sub-01/[ses-a/]anat/P_desc-brain_mask.nii.gz      uint8 0/1                (brain_mask)
//                       P_desc-preproc_T1w.nii.gz     bias-corrected T1, float (biascorr)
//                       P_dseg.nii.gz                 0 bg, 1 CSF, 2 GM, 3 WM  (seg), dseg.tsv at the root
//                       P_label-CSF|GM|WM_probseg.nii.gz partial volumes      (pve_csf|gm|wm)
//                       P_desc-layers_T1w.nii.gz      the layered 12-bit volume (layers)
//   each with a JSON sidecar (Sources; Type for the mask; the layered volume's carries
//   layers.json's fields, the layerlens version and the options), and
//   sub-01/figures/P_desc-qc_T1w.png                  the QC picture (mri/qc_image.hpp)
// The voxels are exactly those `layerlens mri` writes for the same T1 and options.
// The derivative root also gets dataset_description.json, dseg.tsv and a .bidsignore for
// what the validator does not know (figures/, logs/, the group report).
#include <filesystem>
#include <string>
#include <vector>

#include "bids/dataset.hpp"
#include "core/progress.hpp"
#include "core/volume.hpp"
#include "mri/pipeline.hpp"

namespace ll::bids {

// The derivative folder inside OUTPUT_DIR.
inline constexpr const char* kPipelineName = "layerlens";

struct ParticipantOptions {
  double frac = 0.5;          // brain extraction's fractional threshold (layerlens mri -f)
  int threads = 0;            // 0: all cores
  bool skipExisting = false;  // write only the files that are missing; a complete scan is skipped
  mri::BiasMethod bias = mri::PipelineOptions{}.bias;  // layerlens mri --bias
  // --mem-cap-gib: the T1's read and the pipeline's buffers (mri/footprint.hpp); a scan over it
  // fails (recorded like any other failure) before anything is allocated.
  std::uint64_t memoryCap = kDefaultMemoryCap;
};

// One output file of a scan, relative to the derivative root.
struct OutputFile {
  std::string relPath;
  std::string kind;  // "brain_mask", "preproc", "dseg", "probseg_csf", ..., "layers", "qc", "*.json" sidecars
};

// Every file a scan's derivatives consist of (images, their sidecars and the QC picture).
std::vector<OutputFile> scanOutputs(const T1wScan& scan);

// The derivative file name for a scan: its entities, then `label-` and/or `desc-` (BIDS order:
// label before desc), then the suffix and extension. ("sub-01_run-1", "", "brain", "mask",
// ".nii.gz") -> "sub-01_run-1_desc-brain_mask.nii.gz".
std::string derivativeName(const Entities& source, const std::string& label, const std::string& desc,
                           const std::string& suffix, const std::string& extension);

// The error record of a failed scan: logs/<source stem>_error.txt under the derivative root.
std::filesystem::path errorRecord(const std::filesystem::path& derivRoot, const T1wScan& scan);

struct ScanStatus {
  T1wScan scan;
  enum class State { Done, Skipped, Failed } state = State::Done;
  std::string message;     // the error for Failed
  bool inputError = true;  // Failed with bad input (else an internal error)
};

struct ParticipantResult {
  std::vector<ScanStatus> scans;
  int failed() const;
};

// Runs the pipeline on each scan and writes its derivatives atomically. A scan that fails (its
// T1 cannot be read, the pipeline rejects it) is recorded (errorRecord, the message) and the
// others go on; a scan that succeeds removes its old error record. Every scan's folders are
// cleared of the temporaries a killed run left behind (core/atomic_file.hpp), skipped scans too. `bidsRoot`: the source dataset (for dataset_description.json's links).
ParticipantResult runParticipants(const std::filesystem::path& bidsRoot,
                                  const std::filesystem::path& outputDir, const std::vector<T1wScan>& scans,
                                  const ParticipantOptions& options, const Sinks& sinks = {});

// The derivative root's dataset_description.json text (BIDS 1.8: Name, BIDSVersion,
// DatasetType "derivative", GeneratedBy layerlens with its version, SourceDatasets and
// DatasetLinks "raw" to the source dataset, whose name and DOI are copied when it has them).
std::string derivativeDescription(const std::filesystem::path& bidsRoot);

// dseg.tsv: index, name, abbreviation, color (#rrggbb, the QC picture's tints).
std::string dsegTsv();

}  // namespace ll::bids
