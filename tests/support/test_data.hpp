#pragma once
// Where tests find the shared scans and where they may write.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace ll::test {

// The folder with the shared scans: $LAYERLENS_DATA, else the build's default.
std::filesystem::path dataRoot();

// Path of a file under the data root, e.g. dataPath("ct/x.nii.gz").
inline std::filesystem::path dataPath(const std::string& rel) { return dataRoot() / rel; }

// A fresh scratch folder under the build tree for this test.
std::filesystem::path scratchDir();

// The build tree's bin/ folder ($LAYERLENS_BIN_DIR/bin, set by ctest).
std::filesystem::path binDir();

// The layerlens executable in the build tree (for CLI tests).
inline std::filesystem::path layerlensExe() { return binDir() / "layerlens"; }

}  // namespace ll::test

// Skip (with the reason) when a shared data file is missing; CI has them all.
#define LL_REQUIRE_DATA(path)                                                         \
  do {                                                                                \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "missing test data: " << (path); \
  } while (0)
