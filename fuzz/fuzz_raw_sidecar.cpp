// libFuzzer target: the RAW JSON sidecar parser must turn any bytes into a sidecar or an
// ll::InputError, never a crash or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.hpp"
#include "io/raw_sidecar.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto sc = ll::io::parseRawSidecar(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
    // A parsed sidecar must describe a sane grid.
    if (sc.geometry.dims.x < 1 || sc.geometry.dims.y < 1 || sc.geometry.dims.z < 1) __builtin_trap();
    if (!(sc.geometry.spacing.x > 0) || !(sc.geometry.spacing.y > 0) || !(sc.geometry.spacing.z > 0)) __builtin_trap();
  } catch (const ll::Error&) {
  }
  return 0;
}
