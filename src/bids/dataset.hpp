#pragma once
// A BIDS dataset as `layerlens bids` sees it: the T1-weighted scans
// `sub-<label>/[ses-<label>/]anat/sub-<label>[_ses-<label>][_<key>-<value>...]_T1w.nii[.gz]`,
// with the dataset's `.bidsignore` honoured (BIDS specification 1.8, "Common principles" and
// "Anatomical imaging data"). Several runs (or acq-/rec-/ce- variants) of one subject and session
// are separate scans; each gets its own derivatives.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ll::bids {

// The entities of a BIDS file name, in the order the name gives them, its suffix ("T1w") and
// extension (".nii.gz"). "sub-01_ses-a_run-2_T1w.nii.gz" -> {sub 01, ses a, run 2}, T1w, .nii.gz.
struct Entities {
  std::vector<std::pair<std::string, std::string>> pairs;
  std::string suffix;
  std::string extension;

  // The value of `key` ("" when the name has no such entity).
  std::string get(const std::string& key) const;
  // "sub-01_ses-a_run-2": the entities joined, the stem that derivatives of this file share.
  std::string prefix() const;
};

// Parses a file name (not a path). nullopt when it is not a BIDS name: entities are
// `key-label` with lowercase alphanumeric keys and alphanumeric labels, the first is `sub`,
// the suffix is alphanumeric, the extension starts at the first dot.
std::optional<Entities> parseEntities(const std::string& fileName);

// The `.bidsignore` of a dataset: gitignore-style patterns, one a line (`#` comments, `!`
// negation, a trailing `/` for folders only, a leading `/` or an inner `/` anchors the pattern
// at the dataset root, `**` crosses folders). Matching is by glibc fnmatch(3); the rules around
// it are written here because Debian packages no C or C++ gitignore matcher.
class IgnoreRules {
 public:
  IgnoreRules() = default;
  explicit IgnoreRules(const std::string& text);
  // Reads <root>/.bidsignore; no rules when there is none.
  static IgnoreRules forDataset(const std::filesystem::path& root);
  // relPath: '/'-separated, relative to the dataset root. A path is ignored when it or any
  // folder above it matches (last matching rule wins, as in git).
  bool ignored(const std::string& relPath, bool isDir) const;

 private:
  struct Rule {
    std::string glob;
    bool negate = false, dirOnly = false, anchored = false;
  };
  bool matchOne(const std::string& relPath, bool isDir) const;
  std::vector<Rule> rules_;
};

struct T1wScan {
  std::filesystem::path path;  // the file
  std::string relPath;         // '/'-separated, relative to the dataset root
  Entities entities;
  std::string subject() const { return entities.get("sub"); }
  std::string session() const { return entities.get("ses"); }
};

struct DiscoveryOptions {
  std::vector<std::string> participants;  // labels, with or without "sub-"; empty: all
  std::vector<std::string> sessions;      // labels, with or without "ses-"; empty: all
};

// "sub-01" or "01" -> "01" (BIDS Apps take either form).
std::string stripPrefix(const std::string& label, const std::string& key);

// The T1w scans of the dataset at `root`, sorted by path. Throws InputError when root is not a
// folder, has no dataset_description.json, a requested participant or session has no T1w scan,
// or nothing is found. Files whose name entities disagree with their folders
// (sub-02/anat/sub-01_T1w.nii.gz) are InputErrors too: the validator rejects them.
std::vector<T1wScan> findT1wScans(const std::filesystem::path& root, const DiscoveryOptions& options = {});

// The participant labels of `scans` ("01", ...), each once, sorted.
std::vector<std::string> participantLabels(const std::vector<T1wScan>& scans);

}  // namespace ll::bids
