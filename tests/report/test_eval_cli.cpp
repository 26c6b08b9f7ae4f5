// `layerlens eval` end to end on a phantom head written here (tests/mri/phantom.hpp): the data
// file names the phantom's files; exit 0 when every target is met, 3 when one is not, 2 for a
// malformed data file or a missing data file; the shipped data file is found beside the binary.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>

#include "../mri/phantom.hpp"
#include "io/volume_io.hpp"
#include "mri/grid.hpp"
#include "support/run_cli.hpp"

using namespace ll;
namespace fs = std::filesystem;

namespace {

// data/head.nii.gz (int16 phantom), data/brain.nii.gz (the phantom inside the brain),
// data/brain_mask.nii.gz and data/seg.nii.gz (the phantom's own labels).
fs::path writePhantomData(const fs::path& dir) {
  const test::Phantom ph = test::makePhantom({});
  const Mat4 w = Mat4::scale(ph.image.spacing) * Mat4::translation({-36, -40, -36});
  Volume head(ph.image.dims, VoxelType::Int16, w), brain(ph.image.dims, VoxelType::Int16, w);
  for (std::int64_t n = 0; n < head.voxelCount(); ++n) {
    head.dataAs<std::int16_t>()[n] = std::int16_t(std::lround(ph.image[n]));
    brain.dataAs<std::int16_t>()[n] = ph.brain[n] ? head.dataAs<std::int16_t>()[n] : 0;
  }
  const fs::path d = dir / "data";
  fs::create_directories(d);
  io::writeVolume(head, d / "head.nii.gz");
  io::writeVolume(brain, d / "brain.nii.gz");
  io::writeVolume(mri::toVolume(ph.brain, head, VoxelType::UInt8), d / "brain_mask.nii.gz");
  io::writeVolume(mri::toVolume(ph.labels, head, VoxelType::UInt8), d / "seg.nii.gz");
  return d;
}

fs::path writeSpec(const fs::path& dir, const std::string& name, const std::string& diceTarget) {
  const fs::path p = dir / name;
  std::ofstream f(p);
  f << R"J({"format": "layerlens-eval/1", "all": ["strip", "tissue"], "suites": {
    "strip": {"cases": [{"kind": "skullstrip", "title": "phantom extraction",
      "files": {"head": "head.nii.gz", "reference": "brain_mask.nii.gz"}, "qc": "qc_phantom.png",
      "rows": [{"metric": "dice", "label": "phantom: Dice", "target": ")J"
    << diceTarget << R"J(", "digits": 4},
               {"metric": "p95_surface_voxels", "label": "phantom: p95 (voxels)", "digits": 2},
               {"metric": "brain_volume_ml", "label": "phantom: brain volume"}]}]},
    "tissue": {"cases": [{"kind": "segmentation",
      "files": {"brain": "brain.nii.gz", "mask": "brain_mask.nii.gz", "seg": "seg.nii.gz"},
      "rows": [{"metric": "dice_seg_gm", "label": "phantom: Dice GM", "target": ">= 0.8", "digits": 4},
               {"metric": "dice_seg_wm", "label": "phantom: Dice WM", "target": ">= 0.8", "digits": 4},
               {"metric": "pve_volumes_ml", "label": "phantom: PVE volumes"}]}]}}})J";
  return p;
}

// The measured column of the table row whose metric is `metric` (NaN when absent).
double measured(const std::string& out, const std::string& metric) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex("\\| " + metric + " \\| [^|]* \\| ([0-9.]+) \\|")))
    return std::nan("");
  return std::stod(m[1]);
}

}  // namespace

TEST(EvalCli, PhantomMeetsTargetsExit0AndMissesExit3) {
  const fs::path dir = test::scratchDir();
  const fs::path data = writePhantomData(dir);
  const fs::path ok = writeSpec(dir, "ok.json", ">= 0.95");
  auto r = test::runCli("eval all --threads 2 --data " + data.string() + " --spec " + ok.string() + " -o " +
                        (dir / "qc").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GE(measured(r.out, "phantom: Dice"), 0.95) << r.out;
  EXPECT_LE(measured(r.out, "phantom: p95 \\(voxels\\)"), 2.0) << r.out;
  EXPECT_GE(measured(r.out, "phantom: Dice GM"), 0.8) << r.out;
  EXPECT_NE(r.out.find("| phantom: Dice | >= 0.95 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| phantom: brain volume | - | "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("QC: " + (dir / "qc" / "qc_phantom.png").string()), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "qc" / "qc_phantom.png"));
  // A target no extraction can meet: the command still runs and prints, but exits 3.
  const fs::path miss = writeSpec(dir, "miss.json", "> 1");
  r = test::runCli("eval strip --threads 2 --data " + data.string() + " --spec " + miss.string() + " -o " +
                   (dir / "qc").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("| phantom: Dice | > 1 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("**no**"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("Dice GM"), std::string::npos) << r.out;  // only the suite asked for
}

TEST(EvalCli, BadInputExits2) {
  const fs::path dir = test::scratchDir();
  {
    std::ofstream(dir / "broken.json")
        << R"({"format": "layerlens-eval/1", "suites": {"s": {"cases": [{"kind": "x"}]}}})";
  }
  auto r = test::runCli("eval s --data " + dir.string() + " --spec " + (dir / "broken.json").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("broken.json: suites.s.cases[0].kind: expected one of"), std::string::npos) << r.out;
  r = test::runCli("eval s --data " + dir.string() + " --spec " + (dir / "none.json").string());
  EXPECT_EQ(r.code, 2) << r.out;
  // The shipped data file is found beside the binary (share/layerlens/eval/mri.json): an unknown
  // suite lists its suites, a data folder without the scans names the first missing file.
  r = test::runCli("eval nosuch --data " + dir.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("skullstrip, tissue, bias, speed, all"), std::string::npos) << r.out;
  r = test::runCli("eval skullstrip --data " + dir.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("mni152_t1_2mm_head.nii.gz: missing evaluation file"), std::string::npos) << r.out;
}
