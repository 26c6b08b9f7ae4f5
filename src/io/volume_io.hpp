#pragma once
// Reading and writing volumes in the formats people use. (Owned by the io module; issue 2.)
//
//   readVolume("x.nii.gz")            NIfTI-1/2, .nii/.nii.gz/.hdr+.img, 3-D or one frame of 4-D,
//                                     via nifti_clib, geometry and values as nibabel reads them
//   readVolume("x.nrrd" | ".nhdr")    NRRD, attached/detached, gzip, via ITK
//   readVolume("x.mha" | ".mhd")      MetaImage, via ITK
//   readVolume("dicom_folder/")       DICOM series via GDCM (sorted, rescaled to HU, tilt handled)
//   readVolume("x.raw")               RAW with a JSON sidecar "x.raw.json" (or x.json), or geometry
//                                     given in ReadOptions::raw
//   readVolume("x.inv3")              InVesalius 3 project (gzip tar of main.plist + matrix.dat)
//
// The returned Volume's worldFromVoxel is in RAS+ mm (ITK's LPS is converted at this boundary).
// Every failure on bad input is an ll::InputError naming the file, the field and what was expected.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/volume.hpp"

namespace ll::io {

struct RawGeometry {
  Dims dims{};
  VoxelType type = VoxelType::Int16;
  // Set for file types a Volume does not hold ("int8", "uint32", "float64", ...): the reader
  // converts them as the other readers do (int8 -> int16, float64 -> float32, ...).
  std::string fileType;
  Vec3 spacing{1, 1, 1};
  bool bigEndian = false;
  std::uint64_t headerBytes = 0;
  std::optional<Mat4> worldFromVoxel;  // RAS+; default diag(spacing)
};

struct ReadOptions {
  std::optional<RawGeometry> raw;       // geometry for headerless RAW (overrides a sidecar)
  std::string dicomSeries;              // SeriesInstanceUID (or its index) when a folder holds several
  // A gantry-tilted or unevenly spaced DICOM series is resampled onto an orthogonal grid
  // (meta "dicom_tilt" says so); set this to refuse it with an InputError instead.
  bool dicomRefuseResample = false;
  std::uint64_t memoryCap = kDefaultMemoryCap;
  // The 3-D volume to read from a 4-D file (fMRI, multi-echo, DWI): 0-based. Readers refuse a
  // frame past the file's count with an InputError naming it; meta "frames" holds the count.
  int frame = 0;
};

Volume readVolume(const std::filesystem::path& path, const ReadOptions& options = {});

// The format readVolume would use: "nifti", "nrrd", "metaimage", "dicom", "raw", "raw-slices",
// "inv3", or "" when unknown. Decided by extension, then by the file's magic bytes.
std::string detectFormat(const std::filesystem::path& path, const ReadOptions& options = {});

// Geometry for headerless RAW from command-line text: dims "64,64,93", type "int16",
// spacing "3.2,3.2,1.5" (default 1,1,1). Throws InputError(context, "--raw-...", ...) on bad text.
RawGeometry parseRawGeometry(const std::string& dims, const std::string& type, const std::string& spacing,
                             bool bigEndian, std::uint64_t headerBytes, const std::string& context = "command line");

// Writes by extension: .nii / .nii.gz (NIfTI-1), .raw (RAW + "<name>.json" sidecar), and
// whatever else ITK writes (.nrrd, .mha, .mhd). Atomic.
void writeVolume(const Volume& volume, const std::filesystem::path& path);

}  // namespace ll::io
