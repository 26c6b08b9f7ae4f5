#pragma once
// The BIDS dataset the workflow tests run on, built from the shared T1 scans by symlinks:
//   sub-01/ses-1/anat/sub-01_ses-1_T1w.nii.gz   Colin27 (mri/colin27_ch2_t1_1mm_head_with_skull.nii.gz)
//   sub-02/anat/sub-02_run-1_T1w.nii.gz         Chris (mri/chris_t1_head_with_skull.nii.gz)
//   sub-03/anat/sub-03_T1w.nii.gz               Colin27 again (a second scan of the same head)
//   sub-04/anat/sub-04_T1w.nii.gz               not a NIfTI file: its job must fail with the reader's message
//   sub-02/anat/sub-02_run-2_T1w.nii.gz         unreadable too, but listed in .bidsignore
// and the checks every test makes on the derivatives.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "bids/dataset.hpp"
#include "bids/participant.hpp"
#include "core/atomic_file.hpp"
#include "io/volume_io.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace ll::test::bidswf {
namespace fs = std::filesystem;

inline fs::path colin() { return dataPath("mri/colin27_ch2_t1_1mm_head_with_skull.nii.gz"); }
inline fs::path chris() { return dataPath("mri/chris_t1_head_with_skull.nii.gz"); }

// The T1 each good scan links to, by its relative path.
inline std::vector<std::pair<std::string, fs::path>> goodScans() {
  return {{"sub-01/ses-1/anat/sub-01_ses-1_T1w.nii.gz", colin()},
          {"sub-02/anat/sub-02_run-1_T1w.nii.gz", chris()},
          {"sub-03/anat/sub-03_T1w.nii.gz", colin()}};
}
inline const char* kBrokenScan = "sub-04/anat/sub-04_T1w.nii.gz";

inline void writeFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

inline fs::path makeDataset(const fs::path& dir) {
  const fs::path ds = dir / "bids";
  writeFile(ds / "dataset_description.json", R"({"Name": "LayerLens test cohort", "BIDSVersion": "1.8.0"})");
  for (const auto& [rel, src] : goodScans()) {
    fs::create_directories((ds / rel).parent_path());
    fs::create_symlink(src, ds / rel);
  }
  writeFile(ds / kBrokenScan, "this is not a NIfTI file\n");
  writeFile(ds / "sub-02/anat/sub-02_run-2_T1w.nii.gz", "ignored\n");
  writeFile(ds / ".bidsignore", "**/*_run-2_*\n");
  return ds;
}

inline fs::path sourceDir() { return LAYERLENS_SOURCE_DIR; }

// snakemake on the workflow, with this build's layerlens; extra: more snakemake options.
inline std::string snakemakeCommand(const fs::path& ds, const fs::path& out, const fs::path& workdir,
                                    const std::string& extra) {
  return "cd '" + workdir.string() + "' && snakemake -s '" + (sourceDir() / "workflow/Snakefile").string() +
         "' --config bids='" + ds.string() + "' out='" + out.string() + "' layerlens='" +
         layerlensExe().string() + "' " + extra;
}

inline bool haveSnakemake() { return runShell("command -v snakemake >/dev/null 2>&1").code == 0; }

inline std::string readText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

inline bool sameVoxels(const Volume& a, const Volume& b) {
  return a.dims() == b.dims() && a.type() == b.type() && a.byteSize() == b.byteSize() &&
         std::memcmp(a.data(), b.data(), a.byteSize()) == 0;
}

// The scans of the test dataset as ll::bids sees them.
inline std::vector<bids::T1wScan> scansOf(const fs::path& ds) { return bids::findT1wScans(ds); }

// Every file a good scan has, every .nii.gz under the output reads, no temporaries are left,
// and the offline BIDS-Derivatives rules hold: names parse as BIDS with the folders' entities,
// every image has a JSON sidecar with Sources, the root has dataset_description.json
// (DatasetType derivative, GeneratedBy) and dseg.tsv; anything else is in .bidsignore.
inline void checkDerivatives(const fs::path& ds, const fs::path& out) {
  const fs::path root = out / bids::kPipelineName;
  for (const auto& scan : scansOf(ds)) {
    const bool good = scan.relPath != kBrokenScan;
    for (const auto& f : bids::scanOutputs(scan))
      EXPECT_EQ(fs::is_regular_file(root / f.relPath), good) << f.relPath;
  }
  const auto desc = nlohmann::json::parse(readText(root / "dataset_description.json"));
  EXPECT_EQ(desc["DatasetType"], "derivative");
  EXPECT_EQ(desc["GeneratedBy"][0]["Name"], "layerlens");
  EXPECT_TRUE(desc.contains("BIDSVersion") && desc.contains("Name"));
  EXPECT_EQ(desc["DatasetLinks"]["raw"], "file://" + fs::absolute(ds).lexically_normal().string());
  EXPECT_EQ(readText(root / "dseg.tsv").substr(0, 5), "index");
  const bids::IgnoreRules ignore = bids::IgnoreRules::forDataset(root);
  int images = 0;
  for (fs::recursive_directory_iterator it(root), end; it != end; ++it) {
    const std::string rel = fs::relative(it->path(), root).generic_string();
    const std::string name = it->path().filename().string();
    EXPECT_FALSE(isTemporary(it->path())) << "temporary left: " << rel;
    if (it->is_directory() || ignore.ignored(rel, false)) continue;
    if (rel == "dataset_description.json" || rel == "dseg.tsv" || rel == ".bidsignore") continue;
    const auto e = bids::parseEntities(name);
    ASSERT_TRUE(e) << "not a BIDS name: " << rel;
    std::string folders =
        "sub-" + e->get("sub") + "/" + (e->get("ses").empty() ? "" : "ses-" + e->get("ses") + "/") + "anat/";
    EXPECT_EQ(rel.rfind(folders, 0), 0u) << rel;
    if (e->extension == ".nii.gz") {
      ++images;
      EXPECT_NO_THROW(io::readVolume(it->path())) << rel;
      const fs::path sidecar = it->path().parent_path() / (name.substr(0, name.size() - 7) + ".json");
      ASSERT_TRUE(fs::is_regular_file(sidecar)) << rel;
      const auto j = nlohmann::json::parse(readText(sidecar));
      ASSERT_TRUE(j.contains("Sources")) << sidecar;
      EXPECT_EQ(j["Sources"][0].get<std::string>().rfind("bids:raw:sub-" + e->get("sub") + "/", 0), 0u)
          << sidecar;
      if (e->suffix == "mask") {
        EXPECT_EQ(j["Type"], "Brain");
      }
    } else {
      EXPECT_EQ(e->extension, ".json") << rel;
    }
  }
  EXPECT_EQ(images, 7 * 3);
}

// The group table's status column per scan.
inline std::map<std::string, std::string> groupStatus(const fs::path& out) {
  std::map<std::string, std::string> s;
  std::ifstream f(out / bids::kPipelineName / "group_volumes.tsv");
  std::string line;
  std::getline(f, line);
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::string c;
    std::istringstream in(line);
    while (std::getline(in, c, '\t')) cells.push_back(c);
    if (cells.size() > 3) s[cells[2]] = cells[3];
  }
  return s;
}

// Each good scan's derivative images against the same files in another output (voxels equal).
inline void expectSameDerivatives(const fs::path& ds, const fs::path& outA, const fs::path& outB) {
  for (const auto& scan : scansOf(ds)) {
    if (scan.relPath == kBrokenScan) continue;
    for (const auto& f : bids::scanOutputs(scan)) {
      if (f.relPath.size() < 7 || f.relPath.compare(f.relPath.size() - 7, 7, ".nii.gz") != 0) continue;
      const fs::path a = outA / bids::kPipelineName / f.relPath, b = outB / bids::kPipelineName / f.relPath;
      if (!fs::exists(a) || !fs::exists(b)) {
        ADD_FAILURE() << "missing " << a << " or " << b;
        continue;
      }
      EXPECT_TRUE(sameVoxels(io::readVolume(a), io::readVolume(b))) << f.relPath;
    }
  }
}

}  // namespace ll::test::bidswf
