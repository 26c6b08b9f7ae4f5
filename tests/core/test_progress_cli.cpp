// `layerlens --progress ...` through the executable: JSON lines a tool can parse (turntable,
// the MRI pipeline's weighted stages, the gradient grid of a big volume), plain lines when
// stderr is not a terminal, the bar when asked, nothing at all with --quiet.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/volume.hpp"
#include "io/volume_io.hpp"
#include "mri/phantom.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"

using namespace ll;
namespace fs = std::filesystem;

namespace {

const char* kSmall = "mri/HeadMRVolume.mhd";  // 48x62x42

struct CliRun {
  int code = -1;
  std::string err;  // stderr only
};

CliRun runStderr(const std::string& args) {
  const std::string cmd = "COLUMNS=80 " + test::layerlensExe().string() + " " + args + " 2>&1 1>/dev/null";
  const test::CliResult c = test::runShell(cmd);
  CliRun r;
  r.code = c.code;
  r.err = c.out;
  return r;
}

std::vector<nlohmann::json> jsonLines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l)) {
    try {
      out.push_back(nlohmann::json::parse(l));
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a JSON line: '" << l << "' (" << e.what() << ")";
    }
  }
  return out;
}

}  // namespace

TEST(ProgressCli, JsonTurntableLines) {
  const fs::path vol = test::dataPath(kSmall);
  LL_REQUIRE_DATA(vol);
  const fs::path out = test::scratchDir();
  const CliRun r = runStderr("--progress json render " + vol.string() + " --size 32 --frames 4 -o " + (out / "t").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto js = jsonLines(r.err);
  ASSERT_GE(js.size(), 6u) << r.err;
  std::vector<double> fractions;
  int frameNotes = 0;
  for (const auto& j : js) {
    if (j.contains("level")) {
      frameNotes += j["message"].get<std::string>().find("frame_000") != std::string::npos;
      continue;
    }
    for (const char* k : {"stage", "fraction", "elapsed_s", "eta_s"}) EXPECT_TRUE(j.contains(k)) << k << ": " << j;
    if (j["stage"] == "turntable") fractions.push_back(j["fraction"].get<double>());
  }
  EXPECT_EQ(frameNotes, 4);  // the per-frame lines are JSON too
  // 0 at the start, then a quarter per frame (JSON lines are throttled to 10 a second, but
  // the first and the last of a stage always come).
  ASSERT_GE(fractions.size(), 2u) << r.err;
  EXPECT_DOUBLE_EQ(fractions.front(), 0.0);
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
  for (std::size_t i = 1; i < fractions.size(); ++i) EXPECT_GT(fractions[i], fractions[i - 1]);
  EXPECT_EQ(js.back()["stage"], "done");
  EXPECT_DOUBLE_EQ(js.back()["fraction"].get<double>(), 1.0);
}

TEST(ProgressCli, QuietPrintsNothing) {
  const fs::path vol = test::dataPath(kSmall);
  LL_REQUIRE_DATA(vol);
  const fs::path out = test::scratchDir();
  for (const char* opts : {"-q", "--quiet --progress json", "--progress bar -q"}) {
    const CliRun r = runStderr(std::string(opts) + " render " + vol.string() + " --size 32 --frames 4 -o " +
                            (out / "q").string());
    EXPECT_EQ(r.code, 0) << opts << ": " << r.err;
    EXPECT_EQ(r.err, "") << opts;
    EXPECT_TRUE(fs::exists(out / "q" / "frame_0003.png")) << opts;
  }
}

TEST(ProgressCli, PlainLinesOffATerminalAndABarWhenAsked) {
  const fs::path vol = test::dataPath(kSmall);
  LL_REQUIRE_DATA(vol);
  const fs::path out = test::scratchDir();
  // auto: stderr is a pipe here, so plain lines, no carriage returns.
  CliRun r = runStderr("render " + vol.string() + " --size 32 --frames 4 -o " + (out / "p").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  for (const char* l : {"layerlens render: turntable: 25% (", "layerlens render: turntable: 50% (",
                        "layerlens render: turntable: 75% (", "layerlens render: turntable: 100% ("})
    EXPECT_NE(r.err.find(l), std::string::npos) << l << " in\n" << r.err;
  // --progress bar: redrawn with '\r', every bar shorter than 80 columns, one newline
  // at the end of the stage.
  r = runStderr("--progress bar render " + vol.string() + " --size 32 --frames 4 -o " + (out / "b").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("\rturntable "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("turntable 100% ["), std::string::npos) << r.err;
  std::string cur;
  for (char c : r.err) {
    if (c == '\r' || c == '\n') {
      if (cur.find("% [") != std::string::npos) {  // bars, not messages
        EXPECT_LT(cur.size(), 80u) << cur;
      }
      cur.clear();
    } else {
      cur += c;
    }
  }
  EXPECT_EQ(r.err.back(), '\n');
  // An unknown style is a usage error.
  r = runStderr("--progress fancy render " + vol.string() + " -o " + (out / "never.png").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(out / "never.png"));
}

// A volume of 2^24 voxels (256^3, the threshold): the gradient grid reports its progress
// (stage "gradients").
TEST(ProgressCli, GradientsOfABigVolume) {
  const fs::path out = test::scratchDir();
  Volume v(Dims{256, 256, 256}, VoxelType::UInt8, Mat4::identity());
  auto* d = v.dataAs<std::uint8_t>();
  for (std::int64_t z = 0; z < 256; ++z)
    for (std::int64_t y = 0; y < 256; ++y)
      for (std::int64_t x = 0; x < 256; ++x) {
        const double r = std::sqrt(double((x - 128) * (x - 128) + (y - 128) * (y - 128) + (z - 128) * (z - 128)));
        d[(z * 256 + y) * 256 + x] = std::uint8_t(r < 100 ? 200 - r : 0);
      }
  io::writeVolume(v, out / "big.nii");
  const CliRun r = runStderr("--progress json render " + (out / "big.nii").string() + " --size 32 -o " + (out / "g.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  double gradients = -1, last = -1;
  for (const auto& j : jsonLines(r.err)) {
    if (j.value("stage", "") != "gradients") continue;
    EXPECT_GE(j["stage_fraction"].get<double>(), last);
    last = gradients = j["stage_fraction"].get<double>();
  }
  EXPECT_DOUBLE_EQ(gradients, 1.0) << r.err;
}

// `layerlens mri` on the analytic phantom: the pipeline's stages in order, one job fraction
// over all of them (weighted: docs/progress.md) that never goes down, then "done".
TEST(ProgressCli, MriJobFractionAcrossStages) {
  const fs::path dir = test::scratchDir();
  test::Phantom ph = test::makePhantom({});
  Volume in(ph.image.dims, VoxelType::Int16, Mat4::scale(ph.image.spacing) * Mat4::translation({-36, -40, -36}));
  for (std::int64_t n = 0; n < in.voxelCount(); ++n) in.dataAs<std::int16_t>()[n] = std::int16_t(std::lround(ph.image[n]));
  io::writeVolume(in, dir / "t1.nii.gz");
  const CliRun r = runStderr("--progress json mri " + (dir / "t1.nii.gz").string() + " -o " + (dir / "out").string() +
                          " --threads 2 --no-qc");
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> order;
  double prev = -1;
  for (const auto& j : jsonLines(r.err)) {
    if (j.contains("level")) continue;
    const std::string stage = j["stage"];
    if (order.empty() || order.back() != stage) order.push_back(stage);
    EXPECT_GE(j["fraction"].get<double>(), prev) << j;
    prev = j["fraction"].get<double>();
  }
  const std::vector<std::string> expect{"read", "brain extraction", "bias field (N4)", "segmentation", "band remap", "write", "done"};
  EXPECT_EQ(order, expect) << r.err;
  EXPECT_DOUBLE_EQ(prev, 1.0);
}
