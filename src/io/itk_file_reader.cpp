// NRRD and MetaImage through ITK (geometry and values exactly as the header says, LPS -> RAS).
#include "core/error.hpp"
#include "io/file_type.hpp"
#include "io/formats.hpp"
#include "io/itk_volume_io.hpp"

namespace ll::io::detail {

Volume readItkFile(const std::filesystem::path& path, const std::string& format, const ReadOptions& opt) {
  const std::string file = path.string();
  ItkRead r = readWithItk(path, format == "nrrd" ? ItkFormat::Nrrd : ItkFormat::Meta, opt.memoryCap);
  Volume& v = r.volume;
  checkAffine(v.worldFromVoxel(), file, format == "nrrd" ? "space directions" : "ElementSpacing/TransformMatrix");
  v.meta()["format"] = format;
  v.meta()["stored_as"] = r.fileType;
  v.meta()["geometry_source"] = format == "nrrd" ? "space directions/origin" : "TransformMatrix/Offset/ElementSpacing";
  return std::move(v);
}

}  // namespace ll::io::detail
