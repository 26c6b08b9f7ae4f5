#include "core/error.hpp"
#include "io/formats.hpp"
namespace ll::io::detail {
Volume readDicom(const std::filesystem::path& p, const ReadOptions&) { throw UnsupportedError(p.string(), "format", "DICOM not yet"); }
}
