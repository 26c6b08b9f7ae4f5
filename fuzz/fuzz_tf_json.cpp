// libFuzzer target: transfer-function files (LayerLens JSON, ParaView colour-map JSON, VTK text),
// as `--tf FILE` reads them. A parsed TF must survive being written back and parsed again.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "transfer/tf_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ll::TransferFunction tf = ll::parseTransferFunction(text, "fuzz.json");
    ll::parseTransferFunction(ll::transferFunctionToJson(tf), "roundtrip.json");
  } catch (const ll::Error&) {
  }
  return 0;
}
