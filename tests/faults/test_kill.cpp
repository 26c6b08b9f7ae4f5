// SIGKILL at random moments (issue 19, item 2): `layerlens mri`, `convert`, a `render`
// turntable and `bids` (participant and group level) are killed at 20 points spread over their
// run time; after every kill, each output
// file present must be complete (it reads back with the io readers or the PNG decoder, with the
// dims of an uninterrupted run), the only other files are LayerLens' named temporaries, and at
// the end a rerun completes and leaves no temporary behind (core/atomic_file.hpp).
// Adding a command is one killLoop call with its argv and a check of its outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "bids/participant.hpp"
#include "core/error.hpp"
#include "io/png.hpp"
#include "io/volume_io.hpp"
#include "kill_loop.hpp"
#include "mri/outputs.hpp"
#include "support/downsample.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using namespace ll;

namespace {

constexpr int kKills = 20;
// Kills land at moments of the first run's duration; on a machine whose load changes, later runs
// may finish sooner. A quarter of them inside the run still spreads them over every stage.
constexpr int kMinInside = kKills / 4;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string dimsOf(const Dims& d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

// FNV-1a over bytes: the content fingerprint of the exact checks.
std::uint64_t fnv(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

// Every output present reads back completely; volumes of a name have the dims of the first
// (uninterrupted) run's, PNGs its size. Exact (for commands whose results do not vary from run
// to run): the same voxels, pixels and text, and JSON with the same keys (sidecars hold
// timings). Text files (TSV, HTML, .bidsignore, ...) must end with a newline, TSV rows have the
// header's cell count, HTML ends with </html>. Records what it read, name -> fingerprint.
class OutputChecker {
 public:
  explicit OutputChecker(bool exact = false) : exact_(exact) {}
  void operator()(const fs::path& dir) {
    for (const fs::path& p : test::outputFiles(dir)) {
      const std::string name = fs::relative(p, dir).string();
      std::string what;
      try {
        what = read(p);
      } catch (const std::exception& e) {
        ADD_FAILURE() << name << " is present but incomplete: " << e.what();
        continue;
      }
      auto [it, first] = seen_.emplace(name, what);
      if (!first) {
        EXPECT_EQ(it->second, what) << name << " differs from the uninterrupted run's";
      }
      ++checked_;
    }
  }
  std::size_t names() const { return seen_.size(); }
  int checked() const { return checked_; }

 private:
  std::string read(const fs::path& p) const {
    const std::string ext = p.extension().string();
    if (ext == ".png") {
      const Image img = io::readPng(p);
      return hashed(std::to_string(img.width()) + "x" + std::to_string(img.height()),
                    fnv(img.data(), img.pixelCount() * sizeof(Rgba8)));
    }
    if (p.filename() == "layers.json") {
      mri::parseLayersJson(slurp(p), p);
      return "layers.json";
    }
    if (ext == ".json") {
      const auto j = nlohmann::json::parse(slurp(p));
      if (!j.is_object()) throw std::runtime_error("not a JSON object");
      std::string keys = "json";
      if (exact_)
        for (const auto& [k, v] : j.items()) keys.append(" ").append(k);
      return keys;
    }
    if (ext == ".gz" || ext == ".nii" || ext == ".nrrd" || ext == ".mha") {
      const Volume v = io::readVolume(p);
      return hashed(dimsOf(v.dims()), fnv(v.data(), v.byteSize()));
    }
    const std::string text = slurp(p);
    if (text.empty() || text.back() != '\n') throw std::runtime_error("text without its last newline");
    if (ext == ".tsv") {
      std::istringstream in(text);
      std::string line;
      std::size_t cells = 0;
      for (int row = 0; std::getline(in, line); ++row) {
        const std::size_t n = std::size_t(std::count(line.begin(), line.end(), '\t')) + 1;
        if (row == 0) cells = n;
        else if (n != cells) throw std::runtime_error("a row of " + std::to_string(n) + " cells, the header has " +
                                                      std::to_string(cells));
      }
    }
    if (ext == ".html" && text.find("</html>") == std::string::npos) throw std::runtime_error("no </html>");
    return hashed("text", fnv(text.data(), text.size()));
  }
  // "what", or "what <hash>" when exact.
  std::string hashed(std::string what, std::uint64_t hash) const {
    if (exact_) what.append(" ").append(std::to_string(hash));
    return what;
  }

  bool exact_;
  std::map<std::string, std::string> seen_;
  int checked_ = 0;
};

// The head CT at half resolution (256 x 256 x ~70): the same writers and reads in a few seconds.
fs::path halfCt(const fs::path& dir) {
  const Volume ct = io::readVolume(test::dataPath("ct/ge_hispeed_head_ct_tiltcorrected_hu.nii.gz"));
  io::writeVolume(test::downsampleByStride(ct, 2), dir / "ct_half.nii.gz");
  return dir / "ct_half.nii.gz";
}

// killLoop copies its check; the checker's record of the first run must survive the calls.
std::function<void(const fs::path&)> byRef(OutputChecker& c) {
  return [&c](const fs::path& d) { c(d); };
}

std::vector<std::string> cli(std::initializer_list<std::string> args) {
  std::vector<std::string> v{test::layerlensExe().string(), "--quiet"};
  v.insert(v.end(), args);
  return v;
}

}  // namespace

#if defined(LAYERLENS_SANITIZED)
#define LL_SKIP_KILL_LOOP() GTEST_SKIP() << "kill loops run in the Release suite (tests/faults/CMakeLists.txt)"
#else
#define LL_SKIP_KILL_LOOP() (void)0
#endif

TEST(KillLoop, Convert) {
  LL_SKIP_KILL_LOOP();
  const fs::path ct = test::dataPath("ct/ge_hispeed_head_ct_tiltcorrected_hu.nii.gz");
  LL_REQUIRE_DATA(ct);
  const fs::path dir = test::scratchDir();
  const fs::path in = halfCt(dir);
  OutputChecker check;
  // Two writers: nifti_clib through writeAtomically, and ITK's NRRD writer in a temporary folder.
  for (const char* out : {"ct.nii.gz", "ct.nrrd"}) {
    SCOPED_TRACE(out);
    const auto rep = test::killLoop(cli({"convert", in.string(), "-o", (dir / "out" / out).string()}),
                                    dir / "out", kKills / 2, byRef(check));
    EXPECT_GE(rep.killed, kMinInside / 2) << "too few kills landed inside the run (" << rep.fullSeconds << " s)";
  }
  EXPECT_EQ(check.names(), 2u);
}

TEST(KillLoop, RenderTurntable) {
  LL_SKIP_KILL_LOOP();
  const fs::path ct = test::dataPath("ct/ge_hispeed_head_ct_tiltcorrected_hu.nii.gz");
  LL_REQUIRE_DATA(ct);
  const fs::path dir = test::scratchDir();
  const fs::path in = halfCt(dir);
  OutputChecker check;
  const auto rep = test::killLoop(
      cli({"render", in.string(), "--frames", "24", "--size", "96", "--step", "2", "-o", (dir / "frames").string()}),
      dir / "frames", kKills, byRef(check));
  EXPECT_GE(rep.killed, kMinInside) << "too few kills landed inside the run (" << rep.fullSeconds << " s)";
  EXPECT_EQ(check.names(), 24u);
  EXPECT_EQ(test::outputFiles(dir / "frames").size(), 24u);
}

TEST(KillLoop, Mri) {
  LL_SKIP_KILL_LOOP();
  const fs::path t1 = test::dataPath("mri/colin27_ch2_t1_1mm_head_with_skull.nii.gz");
  LL_REQUIRE_DATA(t1);
  const fs::path dir = test::scratchDir();
  // Colin27 at 3 mm (61 x 73 x 61): the whole pipeline, extraction to outputs, in seconds (at
  // 2 mm a run took 130 s on a 2-core machine shared by eight builds: the loop took 24 min).
  const Volume full = io::readVolume(t1);
  io::writeVolume(test::downsampleByStride(full, 3), dir / "t1_3mm.nii.gz");
  OutputChecker check;
  const auto rep = test::killLoop(cli({"mri", (dir / "t1_3mm.nii.gz").string(), "-o", (dir / "layers").string(),
                                       "--iterations", "4"}),
                                  dir / "layers", kKills, byRef(check));
  EXPECT_GE(rep.killed, kMinInside) << "too few kills landed inside the run (" << rep.fullSeconds << " s)";
  EXPECT_TRUE(fs::exists(dir / "layers" / "layers.json"));
  EXPECT_TRUE(fs::exists(dir / "layers" / "layers.nii.gz"));
  EXPECT_GE(check.names(), 5u);
}

// What a killed writer leaves is named as ours and removed by the next write into the folder.
TEST(AtomicFile, StaleTemporaryOfAKilledWriterIsCleanedByTheNextWrite) {
  const fs::path dir = test::scratchDir();
  fs::create_directories(dir);
  // pid 2^22 + 1 is above Linux's pid_max limit (4194304), so no process has it.
  const fs::path stale = dir / (std::string(kTemporaryPrefix) + "4194305-123-x.nii.gz");
  const fs::path staleFolder = dir / (std::string(kTemporaryPrefix) + "4194305-x.nrrd");
  const fs::path mine = temporaryPathFor(dir / "y.png");
  std::ofstream(stale) << "half";
  fs::create_directories(staleFolder);
  std::ofstream(staleFolder / "x.nrrd") << "half";
  std::ofstream(mine) << "in progress";
  EXPECT_TRUE(isTemporary(stale));
  EXPECT_TRUE(isTemporary(mine));
  EXPECT_FALSE(isTemporary(dir / "x.nii.gz"));
  EXPECT_NE(mine.filename().string().find("y.png"), std::string::npos) << "the extension stays last";
  writeAtomically(dir / "z.txt", [](const fs::path& tmp) { std::ofstream(tmp) << "done"; });
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_FALSE(fs::exists(staleFolder));
  EXPECT_TRUE(fs::exists(mine)) << "a running process's temporary stays";
  EXPECT_EQ(slurp(dir / "z.txt"), "done");
  EXPECT_EQ(removeStaleTemporaries(dir), 0u);
}

// A one-subject BIDS dataset: Colin27 at 4 mm (46 x 55 x 46) as sub-01, the in-loop bias field
// (N4 took 21 of a run's 37 s on the busy 2-core machine; in-loop 7 s in all). Participant level
// (7 images, 7 sidecars, the QC picture, the root files) at 20 random moments and 3 times while
// writing, then the group level over those derivatives (group_volumes.tsv, group_report.html). Both give the same bytes every run, so the
// checks are exact: after the kills the files present and the final rerun are the
// uninterrupted run's, voxel for voxel.
TEST(KillLoop, Bids) {
  LL_SKIP_KILL_LOOP();
  const fs::path t1 = test::dataPath("mri/colin27_ch2_t1_1mm_head_with_skull.nii.gz");
  LL_REQUIRE_DATA(t1);
  const fs::path dir = test::scratchDir();
  const fs::path ds = dir / "bids";
  fs::create_directories(ds / "sub-01/anat");
  std::ofstream(ds / "dataset_description.json") << R"({"Name": "kill loop", "BIDSVersion": "1.8.0"})" << "\n";
  io::writeVolume(test::downsampleByStride(io::readVolume(t1), 4), ds / "sub-01/anat/sub-01_T1w.nii.gz");
  const fs::path out = dir / "out";
  const fs::path root = out / bids::kPipelineName;

  OutputChecker check(true);
  auto rep = test::killLoop(cli({"bids", ds.string(), out.string(), "participant", "--bias", "inloop"}), out, kKills,
                            byRef(check));
  EXPECT_GE(rep.killed, kMinInside) << "too few kills landed inside the run (" << rep.fullSeconds << " s)";
  // The writes are ~1 % of a run (0.3 of 25 s on the busy machine): few of those kills land in
  // one. These runs are killed as soon as a temporary of an image not hit before shows up (the
  // root files, written first, are too small to be seen).
  const auto writes = test::killAtWrites(cli({"bids", ds.string(), out.string(), "participant", "--bias", "inloop"}),
                                         out, 3, byRef(check), ".nii.gz");
  EXPECT_GE(writes.killed, 1) << "no run was killed while writing";
  const auto scans = bids::findT1wScans(ds);
  ASSERT_EQ(scans.size(), 1u);
  const auto outputs = bids::scanOutputs(scans[0]);
  for (const auto& f : outputs) EXPECT_TRUE(fs::is_regular_file(root / f.relPath)) << f.relPath;
  EXPECT_FALSE(fs::exists(root / "logs")) << "no scan failed, so no error record";
  // The scan's files and the root's dataset_description.json, dseg.tsv and .bidsignore.
  EXPECT_EQ(test::outputFiles(out).size(), outputs.size() + 3);
  EXPECT_EQ(check.names(), outputs.size() + 3);

  // The group level over a copy of those derivatives, killed the same way.
  const fs::path participant = dir / "participant";
  fs::rename(out, participant);
  auto copyParticipant = [&](const fs::path& o) { fs::copy(participant, o, fs::copy_options::recursive); };
  rep = test::killLoop(cli({"bids", ds.string(), out.string(), "group"}), out, kKills, byRef(check), copyParticipant);
  EXPECT_GE(rep.killed, kMinInside) << "too few kills landed inside the run (" << rep.fullSeconds << " s)";
  EXPECT_TRUE(fs::is_regular_file(root / "group_volumes.tsv"));
  EXPECT_TRUE(fs::is_regular_file(root / "group_report.html"));
  EXPECT_EQ(test::outputFiles(out).size(), outputs.size() + 5);
  EXPECT_EQ(check.names(), outputs.size() + 5);
  EXPECT_NE(slurp(root / "group_volumes.tsv").find("sub-01\tn/a\tsub-01/anat/sub-01_T1w.nii.gz\tdone\t"),
            std::string::npos)
      << slurp(root / "group_volumes.tsv");
}
