// JSON format, validation errors (one test per rule), presets and the VTK harness's files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "core/error.hpp"
#include "core/volume.hpp"
#include "support/test_data.hpp"
#include "transfer/tf_io.hpp"

namespace ll {
namespace {

const char* kGood = R"({
  "name": "t", "mode": "overlapping",
  "bands": [
    {"name": "a", "b0": 0, "b1": 10, "b2": 20, "b3": 30, "color": [1, 0.5, 0], "opacity": 0.5},
    {"name": "b", "b0": 25, "b1": 40, "b2": 50, "b3": 60, "color": [0, 0, 1], "opacity": 1, "ramp": "linear"}
  ]})";

// Parses text and expects an InputError naming `field` with `what` in its message.
void expectError(const std::string& text, const std::string& field, const std::string& what) {
  try {
    parseTransferFunction(text, "bad.json");
    FAIL() << "no error; expected " << field << ": " << what;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.json");
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

TEST(TfJson, ParsesTheFormat) {
  TransferFunction tf = parseTransferFunction(kGood, "good.json");
  EXPECT_EQ(tf.name, "t");
  ASSERT_EQ(tf.bands.size(), 2u);
  EXPECT_EQ(tf.bands[1].name, "b");
  EXPECT_EQ(tf.bands[0].shape.b1, 10.f);
  EXPECT_EQ(tf.bands[0].shape.g, 0.5f);
  EXPECT_EQ(tf.bands[0].shape.ramp, RampShape::Smooth);
  EXPECT_EQ(tf.bands[1].shape.ramp, RampShape::Linear);
  EXPECT_EQ(tf.units, TfUnits::Data);
}

TEST(TfJson, RoundTrip) {
  TransferFunction tf = loadTransferFunction("ct-head");
  tf.bands[1].shape.ramp = RampShape::Linear;
  tf.opacityUnitVoxels = 2.5f;
  auto path = test::scratchDir() / "rt.json";
  saveTransferFunction(tf, path);
  TransferFunction back = loadTransferFunction(path.string());
  EXPECT_EQ(back.name, tf.name);
  EXPECT_EQ(back.description, tf.description);
  EXPECT_EQ(back.mode, tf.mode);
  EXPECT_EQ(back.units, tf.units);
  EXPECT_EQ(back.opacityUnitVoxels, 2.5f);
  ASSERT_EQ(back.bands.size(), tf.bands.size());
  for (std::size_t i = 0; i < tf.bands.size(); ++i) {
    const Trapezoid &a = tf.bands[i].shape, &b = back.bands[i].shape;
    EXPECT_EQ(back.bands[i].name, tf.bands[i].name);
    EXPECT_EQ(a.b0, b.b0);
    EXPECT_EQ(a.b1, b.b1);
    EXPECT_EQ(a.b2, b.b2);
    EXPECT_EQ(a.b3, b.b3);
    EXPECT_EQ(a.r, b.r);
    EXPECT_EQ(a.g, b.g);
    EXPECT_EQ(a.b, b.b);
    EXPECT_EQ(a.opacity, b.opacity);
    EXPECT_EQ(a.ramp, b.ramp);
  }
  // No temporary left behind.
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(path.parent_path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(TfJsonErrors, CornersOutOfOrder) {
  expectError(replaced(kGood, R"("b1": 40)", R"("b1": 20)"), "bands[1].b1", "b0 <= b1 <= b2 <= b3");
}
TEST(TfJsonErrors, PlateauEndBeforeStart) {
  expectError(replaced(kGood, R"("b2": 20)", R"("b2": 5)"), "bands[0].b2", "b0 <= b1 <= b2 <= b3");
}
TEST(TfJsonErrors, OpacityAboveOne) {
  expectError(replaced(kGood, R"("opacity": 0.5)", R"("opacity": 1.5)"), "bands[0].opacity", "[0, 1]");
}
TEST(TfJsonErrors, OpacityNegative) {
  expectError(replaced(kGood, R"("opacity": 0.5)", R"("opacity": -0.1)"), "bands[0].opacity", "[0, 1]");
}
TEST(TfJsonErrors, ColourOutOfRange) {
  expectError(replaced(kGood, R"([1, 0.5, 0])", R"([1, 2, 0])"), "bands[0].color[1]", "[0, 1]");
}
TEST(TfJsonErrors, ColourWrongLength) {
  expectError(replaced(kGood, R"([1, 0.5, 0])", R"([1, 0.5])"), "bands[0].color", "3 numbers");
}
TEST(TfJsonErrors, DisjointBandsOverlap) {
  expectError(replaced(kGood, R"("mode": "overlapping")", R"("mode": "disjoint")"), "bands[1]", "overlaps band 'a'");
}
TEST(TfJsonErrors, UnknownTopLevelKey) {
  expectError(replaced(kGood, R"("mode")", R"("colour": 1, "mode")"), "colour", "unknown key");
}
TEST(TfJsonErrors, UnknownBandKey) {
  expectError(replaced(kGood, R"("opacity": 0.5)", R"("opacity": 0.5, "alpha": 1)"), "bands[0].alpha", "unknown key");
}
TEST(TfJsonErrors, WrongTypeNumber) {
  expectError(replaced(kGood, R"("b0": 25)", R"("b0": "25")"), "bands[1].b0", "expected a number, got string");
}
TEST(TfJsonErrors, WrongTypeBands) {
  expectError(R"({"name": "x", "bands": {"a": 1}})", "bands", "expected an array");
}
TEST(TfJsonErrors, MissingField) {
  expectError(replaced(kGood, R"("b3": 30, )", ""), "bands[0].b3", "missing");
}
TEST(TfJsonErrors, BadMode) {
  expectError(replaced(kGood, R"("overlapping")", R"("additive")"), "mode", "expected \"overlapping\"");
}
TEST(TfJsonErrors, BadRamp) {
  expectError(replaced(kGood, R"("linear")", R"("cubic")"), "bands[1].ramp", "\"smooth\" or \"linear\"");
}
TEST(TfJsonErrors, DuplicateName) {
  expectError(replaced(kGood, R"("name": "b")", R"("name": "a")"), "bands[1].name", "unique");
}
TEST(TfJsonErrors, FractionUnitsOutOfRange) {
  expectError(replaced(kGood, R"("mode": "overlapping")", R"("units": "fraction")"), "bands[0].b3", "[0, 1]");
}
TEST(TfJsonErrors, MalformedSyntax) { expectError(R"({"name": "x", "bands": [)", "", "malformed JSON"); }
TEST(TfJsonErrors, NotAnObject) { expectError("[1, 2]", "", "expected a JSON object"); }

TEST(TfPresets, AllPresetsLoadAndValidate) {
  auto presets = listPresets();
  std::vector<std::string> names;
  for (const auto& p : presets) {
    names.push_back(p.name);
    EXPECT_FALSE(p.description.empty()) << p.name;
    EXPECT_EQ(p.description.find("(invalid"), std::string::npos) << p.description;
  }
  for (const char* want : {"ct-head", "mri-layers", "mri-t1"})
    EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;

  TransferFunction ct = loadTransferFunction("ct-head");
  EXPECT_EQ(ct.mode, TfMode::Overlapping);
  ASSERT_EQ(ct.bands.size(), 3u);
  EXPECT_EQ(ct.bands[0].name, "skin");
  EXPECT_EQ(ct.bands[1].name, "muscle");
  EXPECT_EQ(ct.bands[2].name, "bone");
  // Bone is opaque where dense bone is (700..2000 HU) and nothing at soft tissue (40 HU).
  EXPECT_GT(ct.evaluate(1000).a, 0.5f);
  EXPECT_EQ(trapezoidWeight(ct.bands[2].shape, 40), 0.f);

  TransferFunction mri = loadTransferFunction("mri-layers");
  EXPECT_EQ(mri.mode, TfMode::Disjoint);
  ASSERT_EQ(mri.bands.size(), 3u);
  EXPECT_EQ(mri.bands[0].name, "csf");
  EXPECT_EQ(mri.bands[0].shape.b0, 1.f);
  EXPECT_EQ(mri.bands[0].shape.b3, 1892.f);
  EXPECT_EQ(mri.bands[1].shape.b0, 1900.f);
  EXPECT_EQ(mri.bands[1].shape.b3, 3013.f);
  EXPECT_EQ(mri.bands[2].shape.b0, 3020.f);
  EXPECT_EQ(mri.bands[2].shape.b3, 4095.f);

  TransferFunction t1 = loadTransferFunction("mri-t1");
  EXPECT_EQ(t1.units, TfUnits::Fraction);
  ASSERT_EQ(t1.bands.size(), 2u);
  EXPECT_EQ(t1.bands[0].name, "scalp");
  EXPECT_EQ(t1.bands[1].name, "brain");
}

TEST(TfPresets, UnknownPresetNamesTheKnownOnes) {
  try {
    loadTransferFunction("no-such-preset");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "preset");
    EXPECT_NE(std::string(e.what()).find("ct-head"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadTransferFunction("/nonexistent/tf.json"), InputError);
}

TEST(TfPresets, EnvironmentFolderComesFirst) {
  auto dir = test::scratchDir();
  {
    std::ofstream f(dir / "ct-head.json");
    f << R"({"name": "mine", "description": "override", "bands": [{"name": "x", "b0": 0, "b1": 1, "b2": 2, "b3": 3, "color": [1, 1, 1], "opacity": 1}]})";
  }
  const char* old = std::getenv("LAYERLENS_PRESETS");
  std::string saved = old ? old : "";
  setenv("LAYERLENS_PRESETS", dir.c_str(), 1);
  TransferFunction tf = loadTransferFunction("ct-head");
  if (old) setenv("LAYERLENS_PRESETS", saved.c_str(), 1);
  else unsetenv("LAYERLENS_PRESETS");
  EXPECT_EQ(tf.name, "mine");
  EXPECT_EQ(loadTransferFunction("ct-head").bands.size(), 3u);
}

TEST(TfPresets, FractionUnitsResolveAgainstTheVolume) {
  Volume v(Dims{4, 4, 4}, VoxelType::UInt8);
  auto* p = v.dataAs<std::uint8_t>();
  for (int i = 0; i < 64; ++i) p[i] = std::uint8_t(i * 4);  // 0 .. 252
  TransferFunction t1 = loadTransferFunction("mri-t1");
  TransferFunction r = resolveUnits(t1, v);
  EXPECT_EQ(r.units, TfUnits::Data);
  EXPECT_FLOAT_EQ(r.bands[1].shape.b1, 0.30f * 252.f);
  EXPECT_FLOAT_EQ(r.bands[0].shape.b0, 0.08f * 252.f);
  // Percentiles of the voxels above the minimum: 50 % of 4..252 is about 128.
  TransferFunction pc = t1;
  pc.units = TfUnits::Percentile;
  pc.bands[1].shape = Trapezoid{10, 50, 50, 90, 1, 1, 1, 1};
  TransferFunction rp = resolveUnits(pc, v);
  EXPECT_NEAR(rp.bands[1].shape.b1, 128.f, 6.f);
  EXPECT_NEAR(rp.bands[1].shape.b0, 4.f + 0.1f * 248.f, 6.f);
}

TEST(TfVtk, ParsesTheHarnessText) {
  const char* text =
      "# comment line\n"
      "ramp linear\n"
      "-600 -400 -150   50   0.90 0.62 0.52   0.03    # skin\n"
      " 250  600 2000 3100   1.00 0.97 0.90   0.80    # bone\n";
  TransferFunction tf = parseTransferFunction(text, "ct_head_hu.txt");
  ASSERT_EQ(tf.bands.size(), 2u);
  EXPECT_EQ(tf.mode, TfMode::Overlapping);
  EXPECT_EQ(tf.bands[0].shape.b0, -600.f);
  EXPECT_EQ(tf.bands[1].shape.b3, 3100.f);
  EXPECT_FLOAT_EQ(tf.bands[0].shape.g, 0.62f);
  EXPECT_FLOAT_EQ(tf.bands[1].shape.opacity, 0.8f);
  EXPECT_EQ(tf.bands[0].shape.ramp, RampShape::Linear);
  // Linear ramp: half way up the bone flank is half the opacity, as in VTK.
  EXPECT_FLOAT_EQ(tf.evaluate(425).a, 0.4f);

  TransferFunction s = parseTransferFunction("ramp smooth\ncombine max\n0 1 2 3 1 1 1 0.5\n", "x.txt");
  EXPECT_EQ(s.bands[0].shape.ramp, RampShape::Smooth);
  EXPECT_EQ(s.mode, TfMode::Max);
  // vtk_bench's default ramp is linear when the file does not say.
  EXPECT_EQ(parseTransferFunction("0 1 2 3 1 1 1 0.5\n", "x.txt").bands[0].shape.ramp, RampShape::Linear);
}

TEST(TfVtk, HarnessTextErrorsNameTheLine) {
  try {
    parseTransferFunction("ramp linear\n0 1 2 3 1 1 1\n", "bad.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "line 2");
    EXPECT_NE(std::string(e.what()).find("8 numbers"), std::string::npos);
  }
  EXPECT_THROW(parseTransferFunction("0 2 1 3 1 1 1 1\n", "bad.txt"), InputError);
  EXPECT_THROW(parseTransferFunction("ramp cubic\n0 1 2 3 1 1 1 1\n", "bad.txt"), InputError);
  EXPECT_THROW(parseTransferFunction("0 1 2 3 1 1 1 x\n", "bad.txt"), InputError);
}

TEST(TfVtk, ParsesTheHarnessJson) {
  TransferFunction tf = parseTransferFunction(
      R"({"ramp": "linear", "combine": "max", "trapezoids": [[980, 1060, 1140, 1200, 0.9, 0.6, 0.5, 0.04], [1500, 1900, 2600, 3000, 1, 0.97, 0.9, 0.6]]})",
      "phantom_ct.json");
  ASSERT_EQ(tf.bands.size(), 2u);
  EXPECT_EQ(tf.mode, TfMode::Max);
  EXPECT_EQ(tf.bands[1].shape.b1, 1900.f);
  EXPECT_EQ(tf.bands[1].shape.ramp, RampShape::Linear);
  expectError(R"({"ramp": "linear", "trapezoids": [[1, 2, 3]]})", "trapezoids[0]", "8 numbers");
}

TEST(TfVtk, LoadsTheSharedBaselineFiles) {
  const std::filesystem::path dir = std::filesystem::path(LAYERLENS_SHARED_BASELINES) / "vtk" / "tf";
  LL_REQUIRE_DATA(dir / "ct_head_hu.txt");
  TransferFunction ct = loadTransferFunction((dir / "ct_head_hu.txt").string());
  ASSERT_EQ(ct.bands.size(), 2u);
  EXPECT_EQ(ct.bands[1].shape.b0, 250.f);
  EXPECT_EQ(ct.bands[1].shape.ramp, RampShape::Linear);
  for (const char* f : {"mri_t1_head_u8.txt", "phantom_ct.txt", "phantom_ct.json"}) {
    TransferFunction t = loadTransferFunction((dir / f).string());
    EXPECT_EQ(t.bands.size(), 2u) << f;
  }
  // The text and JSON phantom files describe the same TF.
  TransferFunction a = loadTransferFunction((dir / "phantom_ct.txt").string());
  TransferFunction b = loadTransferFunction((dir / "phantom_ct.json").string());
  for (float v = 900; v < 3100; v += 7) EXPECT_FLOAT_EQ(a.evaluate(v).a, b.evaluate(v).a) << v;
}

}  // namespace
}  // namespace ll
