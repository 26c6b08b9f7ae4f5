// libFuzzer target: the InVesalius .inv3 reader (libarchive + our plist parser + size checks).
// The same bytes also go straight to the plist parser, which gzip+tar would otherwise shield.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.hpp"
#include "io/inv3.hpp"
#include "io/plist.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    ll::io::parsePlist(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.plist");
  } catch (const ll::Error&) {
  }
  try {
    ll::io::ReadOptions opt;
    opt.memoryCap = std::uint64_t(64) << 20;  // the fuzzer's RSS limit, not the 8 GiB default
    ll::io::readInv3Memory(data, size, "fuzz.inv3", opt);
  } catch (const ll::Error&) {
  }
  return 0;
}
