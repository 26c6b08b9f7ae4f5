// The build-specific paths live in this one file (not in a header every test includes), so the
// other test sources compile identically in any checkout.
#include "test_data.hpp"

#include <cstdlib>

namespace ll::test {

std::filesystem::path dataRoot() {
  if (const char* e = std::getenv("LAYERLENS_DATA"); e && *e) return e;
  return LAYERLENS_DEFAULT_DATA;
}

std::filesystem::path scratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path p = std::filesystem::path(LAYERLENS_TEST_TMP) /
                            (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

std::filesystem::path binDir() {
  if (const char* e = std::getenv("LAYERLENS_BIN_DIR"); e && *e) return std::filesystem::path(e) / "bin";
  return std::filesystem::path(LAYERLENS_BIN_DIR) / "bin";
}

namespace {
// Test programs live under build/tests/, not in bin/, so they find the presets the way the
// installed programs do only through LAYERLENS_PRESETS: point it at the build tree's copy.
const bool kPresetsSet = [] {
  if (!std::getenv("LAYERLENS_PRESETS")) {
    const auto dir = binDir().parent_path() / "share" / "layerlens" / "presets";
    ::setenv("LAYERLENS_PRESETS", dir.c_str(), 0);
  }
  return true;
}();
}  // namespace

}  // namespace ll::test
