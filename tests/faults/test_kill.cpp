// SIGKILL at random moments (issue 19, item 2): `layerlens mri`, `convert` and a `render`
// turntable are killed at 20 points spread over their run time; after every kill, each output
// file present must be complete (it reads back with the io readers or the PNG decoder, with the
// dims of an uninterrupted run), the only other files are LayerLens' named temporaries, and at
// the end a rerun completes and leaves no temporary behind (core/atomic_file.hpp).
// Adding a command is one killLoop call with its argv and a check of its outputs (`layerlens
// bids`: its output folder, and the volumes and JSON it writes).
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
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

// Every output present reads back completely; volumes of a name have the dims of the first
// (uninterrupted) run's, PNGs its size. Returns what it read, name -> "dims" / "WxH" / "json".
class OutputChecker {
 public:
  void operator()(const fs::path& dir) {
    for (const fs::path& p : test::outputFiles(dir)) {
      const std::string name = fs::relative(p, dir).string();
      std::string what;
      try {
        const std::string ext = p.extension().string();
        if (ext == ".png") {
          const Image img = io::readPng(p);
          what = std::to_string(img.width()) + "x" + std::to_string(img.height());
        } else if (p.filename() == "layers.json") {
          mri::parseLayersJson(slurp(p), p);
          what = "layers.json";
        } else if (ext == ".json") {
          what = nlohmann::json::parse(slurp(p)).is_object() ? "json" : "not an object";
        } else {
          what = dimsOf(io::readVolume(p).dims());
        }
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
