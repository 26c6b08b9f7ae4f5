#pragma once
// Where tests find the shared scans and where they may write.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace ll::test {

inline std::filesystem::path dataRoot() {
  if (const char* e = std::getenv("LAYERLENS_DATA"); e && *e) return e;
  return LAYERLENS_DEFAULT_DATA;
}

// Path of a file under the data root, e.g. dataPath("ct/x.nii.gz").
inline std::filesystem::path dataPath(const std::string& rel) { return dataRoot() / rel; }

// A fresh scratch folder under the build tree for this test.
inline std::filesystem::path scratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path p = std::filesystem::path(LAYERLENS_TEST_TMP) /
                            (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

// The layerlens executable in the build tree (for CLI tests).
inline std::filesystem::path layerlensExe() {
  if (const char* e = std::getenv("LAYERLENS_BIN_DIR"); e && *e) return std::filesystem::path(e) / "src/app/cli/layerlens";
  return std::filesystem::path(LAYERLENS_BIN_DIR) / "src/app/cli/layerlens";
}

}  // namespace ll::test

// Skip (with the reason) when a shared data file is missing; CI has them all.
#define LL_REQUIRE_DATA(path)                                                         \
  do {                                                                                \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "missing test data: " << (path); \
  } while (0)
