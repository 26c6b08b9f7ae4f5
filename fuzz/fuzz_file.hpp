#pragma once
// Helpers of the libFuzzer targets whose reader takes a path (ITK, GDCM, nifti_clib and
// readVolume's format detection all work on files): the input bytes are written to a file with
// the right name in a private folder on tmpfs ($TMPDIR when set, else /dev/shm), read back
// through the public entry point, and removed.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/volume_io.hpp"

namespace ll::fuzz {

// A reader may allocate what a 64 MiB volume needs (and ITK a copy); libFuzzer's RSS limit in
// scripts/fuzz.sh is 1 GiB.
inline constexpr std::uint64_t kFuzzMemoryCap = std::uint64_t(64) << 20;

inline const std::filesystem::path& scratchFolder() {
  static const std::filesystem::path dir = [] {
    const char* t = std::getenv("TMPDIR");
    std::string base = t && *t ? t : (std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp");
    std::string templ = base + "/llfuzz-XXXXXX";
    if (!::mkdtemp(templ.data())) std::abort();
    return std::filesystem::path(templ);
  }();
  return dir;
}

inline std::filesystem::path writeInput(const std::uint8_t* data, std::size_t size, const std::string& relPath) {
  const std::filesystem::path p = scratchFolder() / relPath;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return p;
}

// readVolume(target) over the bytes stored as relPath; checks what every successful read must
// give. `target` is the file itself or, for DICOM, its folder.
inline void readVolumeFrom(const std::uint8_t* data, std::size_t size, const std::string& relPath, bool readFolder) {
  const std::filesystem::path file = writeInput(data, size, relPath);
  const std::filesystem::path target = readFolder ? file.parent_path() : file;
  io::ReadOptions opt;
  opt.memoryCap = kFuzzMemoryCap;
  try {
    const Volume v = io::readVolume(target, opt);
    if (v.dims().x < 1 || v.dims().y < 1 || v.dims().z < 1) __builtin_trap();
    if (v.byteSize() > kFuzzMemoryCap) __builtin_trap();  // the cap was not honoured
  } catch (const ll::Error&) {
  }
  std::error_code ec;
  std::filesystem::remove_all(scratchFolder() / *std::filesystem::path(relPath).begin(), ec);
}

}  // namespace ll::fuzz
