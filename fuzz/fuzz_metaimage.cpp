// libFuzzer target: readVolume on MetaImage (.mha; ElementDataFile LOCAL or a file name), via ITK.
// Any bytes must give a Volume or an ll::Error, never a crash, a sanitizer report or an
// allocation past the memory cap.
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ll::fuzz::readVolumeFrom(data, size, "x.mha", false);
  return 0;
}
