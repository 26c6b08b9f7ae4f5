// libFuzzer target: readVolume on NRRD with an attached or detached (data file: ...) payload, via ITK.
// Any bytes must give a Volume or an ll::Error, never a crash, a sanitizer report or an
// allocation past the memory cap.
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ll::fuzz::readVolumeFrom(data, size, "x.nrrd", false);
  return 0;
}
