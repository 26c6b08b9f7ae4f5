// `layerlens tf list|show`: output and exit codes (skipped when the binary is not built).
#include <gtest/gtest.h>

#include <fstream>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace ll {
namespace {

#define LL_REQUIRE_CLI()                                                                         \
  do {                                                                                           \
    if (!std::filesystem::exists(test::layerlensExe())) GTEST_SKIP() << "layerlens not built"; \
  } while (0)

TEST(CliTf, ListNamesThePresets) {
  LL_REQUIRE_CLI();
  auto r = test::runCli("tf list");
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* n : {"ct-head", "mri-layers", "mri-t1"}) EXPECT_NE(r.out.find(n), std::string::npos) << r.out;
}

TEST(CliTf, ShowPrintsRgbaAtValues) {
  LL_REQUIRE_CLI();
  auto r = test::runCli("tf show ct-head --values 20 1000");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("bone"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1000  "), std::string::npos) << r.out;
  auto j = test::runCli("tf show mri-layers --values 2500 --json");
  EXPECT_EQ(j.code, 0) << j.out;
  EXPECT_NE(j.out.find("\"gm\": 1.0"), std::string::npos) << j.out;
}

TEST(CliTf, MalformedFileExitsTwoWithTheReason) {
  LL_REQUIRE_CLI();
  auto path = test::scratchDir() / "bad.json";
  std::ofstream(path) << R"({"name": "x", "bands": [{"name": "a", "b0": 5, "b1": 1, "b2": 6, "b3": 7, "color": [1,1,1], "opacity": 1}]})";
  auto r = test::runCli("tf show " + path.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("bands[0].b1"), std::string::npos) << r.out;
  auto u = test::runCli("tf show no-such-preset");
  EXPECT_EQ(u.code, 2) << u.out;
}

TEST(CliTf, PlotWritesAPng) {
  LL_REQUIRE_CLI();
  auto path = test::scratchDir() / "plot.png";
  auto r = test::runCli("tf show ct-head --plot " + path.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace ll
