#pragma once
// The DICOM tests' link to pydicom: tests/io/dicom_reference.py (copied into the build tree)
// run by Debian's /usr/bin/python3, which has python3-pydicom and python3-numpy. Tests that need
// it skip with the reason when python, pydicom or numpy is missing.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace ll::test {

inline const char* kDebianPython = "/usr/bin/python3";

inline std::filesystem::path dicomReferenceScript() {
  return binDir().parent_path() / "tests" / "io" / "dicom_reference.py";
}

struct HelperResult {
  int code = -1;
  std::string out;  // stdout and stderr together
};

inline HelperResult runDicomHelper(const std::string& args) {
  HelperResult r;
  if (!std::filesystem::exists(kDebianPython)) {
    r.out = std::string(kDebianPython) + " not found";
    return r;
  }
  const std::string cmd =
      std::string(kDebianPython) + " '" + dicomReferenceScript().string() + "' " + args + " 2>&1";
  const test::CliResult c = test::runShell(cmd);
  r.code = c.code;
  r.out = c.out;
  return r;
}

// pydicom's test-file folder (Debian python3-pydicom), or empty with the reason in `why`.
inline std::filesystem::path pydicomTestFiles(std::string& why) {
  const HelperResult r = runDicomHelper("datadir");
  if (r.code != 0) {
    why = "pydicom/numpy for " + std::string(kDebianPython) + " unavailable (" + r.out + ")";
    return {};
  }
  std::string dir = r.out;
  while (!dir.empty() && (dir.back() == '\n' || dir.back() == '\r')) dir.pop_back();
  if (!std::filesystem::is_directory(dir)) {
    why = "pydicom's test files are missing: " + dir;
    return {};
  }
  return dir;
}

}  // namespace ll::test

// Declares `dir` as pydicom's test-file folder, or skips the test with the reason.
#define LL_REQUIRE_PYDICOM(dir)                                            \
  std::string dir##_why;                                                   \
  const std::filesystem::path dir = ll::test::pydicomTestFiles(dir##_why); \
  if (dir.empty()) GTEST_SKIP() << dir##_why
