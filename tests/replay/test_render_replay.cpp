// `layerlens render VOLUME --replay REC --frames N -o DIR`: the movie of a hand session (DIR/frame_0000.png, ...).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "io/png.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"

using namespace ll;

namespace {
double meanAbsDiff(const Image& a, const Image& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.pixelCount(); ++i) {
    s += std::abs(int(a.data()[i].r) - int(b.data()[i].r)) + std::abs(int(a.data()[i].g) - int(b.data()[i].g)) +
         std::abs(int(a.data()[i].b) - int(b.data()[i].b));
  }
  return s / double(3 * a.pixelCount());
}
}  // namespace

TEST(RenderReplay, TwoHandSessionTurnsTheHeadFrameByFrame) {
  auto ct = test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  auto rec = test::dataPath("leap/confidence2.json");
  LL_REQUIRE_DATA(ct);
  LL_REQUIRE_DATA(rec);
  auto dir = test::scratchDir();
  auto r = test::runCli("-q render " + ct.string() + " --tf ct-head --size 96x96 --replay " + rec.string() +
                        " --frames 3 -o " + (dir / "s").string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(std::filesystem::exists(dir / "s" / ("frame_000" + std::to_string(i) + ".png")));
  Image a = io::readPng(dir / "s" / "frame_0000.png"), c = io::readPng(dir / "s" / "frame_0002.png");
  ASSERT_EQ(a.width(), 96);
  // The left hand turns the head during the session: the last frame differs from the first.
  EXPECT_GT(meanAbsDiff(a, c), 1.0);
}

TEST(RenderReplay, NotARecordingIsExit2) {
  auto ct = test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  LL_REQUIRE_DATA(ct);
  auto dir = test::scratchDir();
  auto r = test::runCli("-q render " + ct.string() + " --size 32x32 --replay " + ct.string() + " --frames 2 -o " +
                        (dir / "s").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "s" / "frame_0000.png"));
}
