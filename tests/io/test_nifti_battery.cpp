// NIfTI files written by nibabel (tests/io/nibabel_battery.py: orientations, codes, NIfTI-1/2,
// pairs, every scalar type, scl_*, big-endian, 4-D frames) read with nibabel's affine (to 1e-4)
// and nibabel's get_fdata() values, value for value. And nibabel reads what we write.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "io/volume_io.hpp"
#include "io_test_util.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"

using namespace ll;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Joins with append: GCC 12 reports a false -Wrestrict on chains of std::string operator+
// (GCC bug 105329), which -Werror turns into a build failure.
std::string cat(std::initializer_list<std::string_view> parts) {
  std::string s;
  for (std::string_view p : parts) s.append(p);
  return s;
}

struct CmdResult {
  int code = -1;
  std::string out;
};

CmdResult runCmd(const std::string& cmd) {
  CmdResult r;
  const test::CliResult c = test::runShell(cat({cmd, " 2>&1"}));
  r.code = c.code;
  r.out = c.out;
  return r;
}

// The Python with nibabel: $LAYERLENS_PYTHON, else Debian's python3 (where python3-nibabel
// installs), else python3 on PATH. Empty when none imports nibabel.
std::string nibabelPython() {
  std::vector<std::string> tries;
  if (const char* e = std::getenv("LAYERLENS_PYTHON"); e && *e) tries.push_back(e);
  tries.push_back("/usr/bin/python3");
  tries.push_back("python3");
  for (const auto& py : tries)
    if (runCmd(cat({py, " -c 'import nibabel, numpy'"})).code == 0) return py;
  return {};
}

// The generator is copied beside the test binaries' build folder (tests/io/CMakeLists.txt).
fs::path batteryScript() { return test::binDir().parent_path() / "tests" / "io" / "nibabel_battery.py"; }

std::vector<double> readF64(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::vector<double> v;
  double d;
  while (f.read(reinterpret_cast<char*>(&d), sizeof d)) v.push_back(d);
  return v;
}

Mat4 affineOf(const json& a) {
  Mat4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.m[r][c] = a[r][c].get<double>();
  return m;
}

// Values agree exactly (NaN with NaN), or to float32 precision for types a Volume converts.
bool sameValue(double ours, double theirs, bool lossy) {
  if (std::isnan(theirs)) return std::isnan(ours);
  if (std::isinf(theirs)) return ours == theirs;
  if (!lossy) return ours == theirs;
  return std::fabs(ours - theirs) <= 1.2e-7 * std::max(1.0, std::fabs(theirs));
}

// Checks one manifest case against readVolume; returns how many values were compared.
std::size_t checkCase(const json& c, const fs::path& dir) {
  const std::string name = c["name"];
  SCOPED_TRACE(name);
  fs::path file = c["file"].get<std::string>();
  if (file.is_relative()) file = dir / file;
  io::ReadOptions opt;
  opt.frame = c.value("frame", 0);
  if (c.contains("expect_error")) {
    test::inputErrorOf([&] { io::readVolume(file, opt); }, c["expect_error"].get<std::string>());
    return 0;
  }
  Volume v = io::readVolume(file, opt);
  const auto& d = c["dims"];
  EXPECT_EQ(v.dims(), (Dims{d[0].get<std::int64_t>(), d[1].get<std::int64_t>(), d[2].get<std::int64_t>()}));
  EXPECT_LT(test::maxAffineDiff(v.worldFromVoxel(), affineOf(c["affine"])), 1e-4);
  EXPECT_EQ(v.meta().at("format"), c["format"].get<std::string>());
  if (!c["frames"].is_null()) {
    EXPECT_EQ(v.meta().at("frames"), std::to_string(c["frames"].get<int>()));
  } else {
    EXPECT_EQ(v.meta().count("frames"), 0u);
  }
  const std::vector<double> want =
      readF64(c["values"].get<std::string>().front() == '/' ? fs::path(c["values"].get<std::string>())
                                                            : dir / c["values"].get<std::string>());
  EXPECT_EQ(want.size(), std::size_t(v.voxelCount()));
  if (want.size() != std::size_t(v.voxelCount())) return 0;
  const bool lossy = c["lossy"];
  std::size_t bad = 0;
  for (std::size_t i = 0; i < want.size(); ++i)
    if (!sameValue(v.valueAt(std::int64_t(i)), want[i], lossy) && bad++ < 3)
      ADD_FAILURE() << "voxel " << i << ": ours " << v.valueAt(std::int64_t(i)) << ", nibabel " << want[i];
  EXPECT_EQ(bad, 0u);
  return want.size();
}

class NibabelBattery : public ::testing::Test {
 protected:
  void SetUp() override {
    py_ = nibabelPython();
    if (py_.empty()) GTEST_SKIP() << "nibabel missing (Debian python3-nibabel; or set LAYERLENS_PYTHON)";
    ASSERT_TRUE(fs::exists(batteryScript())) << batteryScript();
  }
  std::string py_;
};

}  // namespace

TEST_F(NibabelBattery, EveryFileReadsWithNibabelsAffineAndValues) {
  const fs::path dir = test::scratchDir();
  const CmdResult gen = runCmd(cat({py_, " ", batteryScript().string(), " ", dir.string()}));
  ASSERT_EQ(gen.code, 0) << gen.out;
  std::ifstream mf(dir / "manifest.json");
  const json m = json::parse(mf);
  const auto& cases = m["cases"];
  ASSERT_GT(cases.size(), 90u);
  std::size_t values = 0, errors = 0;
  for (const auto& c : cases) {
    values += checkCase(c, dir);
    errors += c.contains("expect_error") ? 1 : 0;
  }
  EXPECT_EQ(errors, 5u);
  EXPECT_GT(values, 25000u);  // 28122 voxels in the battery as written
}

TEST_F(NibabelBattery, NibabelReadsWhatWeWrite) {
  const fs::path dir = test::scratchDir();
  // Oblique, sheared, scaled and flipped volumes of every Volume type, .nii and .nii.gz.
  std::vector<fs::path> written;
  std::vector<Mat4> affines;
  int n = 0;
  for (VoxelType t :
       {VoxelType::UInt8, VoxelType::Int16, VoxelType::UInt16, VoxelType::Int32, VoxelType::Float32}) {
    Mat4 a = Mat4::identity();
    const double c = std::cos(0.4), s = std::sin(0.4);
    a.m[0][0] = -0.9 * c;
    a.m[0][1] = -1.1 * s;
    a.m[0][2] = 0.3;  // shear in the third column
    a.m[1][0] = 0.9 * s;
    a.m[1][1] = 1.1 * c;
    a.m[1][2] = 0.2;
    a.m[2][2] = 2.5;
    a.m[0][3] = 12.5;
    a.m[1][3] = -40.25;
    a.m[2][3] = 7.0 + n;
    Volume v(Dims{6, 5, 4}, t, a);
    dispatchVoxelType(t, [&](auto tag) {
      using T = decltype(tag);
      for (std::int64_t i = 0; i < v.voxelCount(); ++i) v.dataAs<T>()[i] = T((i * 37 + 11) % 251);
    });
    if (t == VoxelType::Int16) v.setRescale(0.5, -3.25);
    std::string name = "w";
    name += std::to_string(n);
    name += n % 2 ? ".nii" : ".nii.gz";
    const fs::path p = dir / name;
    io::writeVolume(v, p);
    written.push_back(p);
    affines.push_back(a);
    ++n;
  }
  std::string cmd = cat({py_, " ", batteryScript().string(), " --dump ", (dir / "dump").string()});
  for (const auto& p : written) cmd = cat({cmd, " ", p.string()});
  fs::create_directories(dir / "dump");
  const CmdResult r = runCmd(cmd);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream mf(dir / "dump" / "manifest.json");
  const json m = json::parse(mf);
  ASSERT_EQ(m["cases"].size(), written.size());
  for (std::size_t i = 0; i < written.size(); ++i) {
    const json& c = m["cases"][i];
    // nibabel reads the sform (code 1) we write, exactly our affine; the qform cannot shear, so it
    // is written with code 0 (else our own reader would take it, docs/io.md).
    EXPECT_EQ(c["sform_code"].get<int>(), 1);
    EXPECT_EQ(c["qform_code"].get<int>(), 0);
    EXPECT_LT(test::maxAffineDiff(affineOf(c["affine"]), affines[i]), 1e-4) << written[i];
    EXPECT_EQ(checkCase(c, dir), 120u);
  }
}
