// libFuzzer target: readVolume on DICOM through the folder path (GDCM series grouping, per-frame geometry, stacking).
// Any bytes must give a Volume or an ll::Error, never a crash, a sanitizer report or an
// allocation past the memory cap.
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ll::fuzz::readVolumeFrom(data, size, "series/x.dcm", true);
  return 0;
}
