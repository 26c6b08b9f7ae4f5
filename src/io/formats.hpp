#pragma once
// The per-format readers and writers behind readVolume / writeVolume (internal to ll::io).
#include <filesystem>
#include <string>

#include "core/volume.hpp"
#include "io/volume_io.hpp"

namespace ll::io::detail {

Volume readNifti(const std::filesystem::path& path, const ReadOptions& opt);
Volume readItkFile(const std::filesystem::path& path, const std::string& format, const ReadOptions& opt);
Volume readDicom(const std::filesystem::path& pathOrFolder, const ReadOptions& opt);
Volume readRaw(const std::filesystem::path& path, const ReadOptions& opt);
Volume readRawSliceFolder(const std::filesystem::path& folder, const ReadOptions& opt);
Volume readInv3(const std::filesystem::path& path, const ReadOptions& opt);

void writeRaw(const Volume& v, const std::filesystem::path& path);

// Lower-case "compound" extension: ".nii.gz", ".nrrd", ... ("" when none).
std::string fullExtension(const std::filesystem::path& p);

}  // namespace ll::io::detail
