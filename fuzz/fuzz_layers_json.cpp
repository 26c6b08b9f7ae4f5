// libFuzzer target: layers.json, the description of a layered volume that `layerlens mri`
// writes and every command reading an MRI folder parses back.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "mri/outputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto info = ll::mri::parseLayersJson(std::string(reinterpret_cast<const char*>(data), size), "/fuzz/layers.json");
    if (info.bands.bands.empty()) __builtin_trap();
  } catch (const ll::Error&) {
  }
  return 0;
}
