// `layerlens render --lens ...`: bad lens options are input errors (exit 2) naming the option.
#include <gtest/gtest.h>

#include "app/cli/cli_lens_options.hpp"
#include "core/error.hpp"
#include "lens_phantoms.hpp"

using namespace ll;

TEST(LensCli, ParsesLensesLayersAndModes) {
  cli::LensCliOptions o;
  o.lenses = {"100,120,40,8", "300,200,30"};
  o.layers = {"gm", "2"};
  o.modes = {"cutaway"};
  LensSet s = cli::makeLensSet(o, test::layersTf(), 512, 512, 700.0);
  ASSERT_EQ(s.count, 2);
  EXPECT_EQ(s.lenses[0].cx, 100.f);
  EXPECT_EQ(s.lenses[0].cy, 120.f);
  EXPECT_EQ(s.lenses[0].radius, 40.f);
  EXPECT_EQ(s.lenses[0].soft, 8.f);
  EXPECT_EQ(s.lenses[0].band, 1);
  EXPECT_EQ(s.lenses[1].band, 2);
  EXPECT_EQ(s.lenses[1].mode, LensMode::Cutaway);  // the last mode repeats
  EXPECT_FALSE(s.lenses[0].hasDepth());
  o.depth = "-20,30";
  s = cli::makeLensSet(o, test::layersTf(), 512, 512, 700.0);
  EXPECT_EQ(s.lenses[0].depthNear, 680.f);
  EXPECT_EQ(s.lenses[0].depthFar, 730.f);
  // --layer alone: one centred lens.
  cli::LensCliOptions c;
  c.layers = {"csf"};
  s = cli::makeLensSet(c, test::layersTf(), 400, 200, 500.0);
  ASSERT_EQ(s.count, 1);
  EXPECT_EQ(s.lenses[0].cx, 200.f);
  EXPECT_EQ(s.lenses[0].band, 0);
}

TEST(LensCli, BadOptionsAreInputErrors) {
  auto bad = [](auto edit, const char* field) {
    cli::LensCliOptions o;
    o.lenses = {"100,100,40"};
    edit(o);
    try {
      cli::makeLensSet(o, test::layersTf(), 512, 512, 700.0);
      ADD_FAILURE() << "no error for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  bad([](auto& o) { o.lenses = {"1,2"}; }, "--lens");
  bad([](auto& o) { o.lenses = {"1,2,x"}; }, "--lens");
  bad([](auto& o) { o.lenses = {"1,2,-3"}; }, "--lens");
  bad([](auto& o) { o.lenses = {"1,2,3,9"}; }, "--lens");
  bad([](auto& o) { o.lenses = {"1,1,1", "1,1,1", "1,1,1", "1,1,1", "1,1,1"}; }, "--lens");
  bad([](auto& o) { o.layers = {"bone"}; }, "--layer");
  bad([](auto& o) { o.layers = {"7"}; }, "--layer");
  bad([](auto& o) { o.modes = {"magnify"}; }, "--lens-mode");
  bad([](auto& o) { o.shape = "star"; }, "--lens-shape");
  bad([](auto& o) { o.depth = "30,10"; }, "--lens-depth");
  bad([](auto& o) { o.fade = 2.f; }, "--context-fade");
  EXPECT_THROW(cli::labelBandsFor("nearest", test::layersTf()), InputError);
  EXPECT_EQ(cli::labelBandsFor("auto", test::layersTf()).count, 3);
  EXPECT_EQ(cli::labelBandsFor("trilinear", test::layersTf()).count, 0);
}
