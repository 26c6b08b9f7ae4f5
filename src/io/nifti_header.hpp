#pragma once
// Our own NIfTI-1/2 header reader and NIfTI-1 writer (zlib only, no ITK).
//
// Why by hand: ITK reads the voxels, but we need the header's raw facts (qform_code, sform_code,
// scl_*, the exact sform) to choose the geometry as the NIfTI standard says and to validate sizes
// before anything allocates; and writing ourselves keeps a sheared sform exact, writes both forms
// with our codes, and sets scl_* (ITK derives the sform from an orthonormalised direction).
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/volume.hpp"
#include "io/file_type.hpp"

namespace ll::io::detail {

struct NiftiHeader {
  int version = 1;                      // 1 or 2
  bool swapped = false;                 // header (and data) are big-endian
  std::array<std::int64_t, 8> dim{};    // dim[0] = rank
  int datatype = 0;
  FileType fileType = FileType::UInt8;  // from datatype
  std::array<double, 8> pixdim{};
  std::int64_t voxOffset = 0;
  double sclSlope = 0, sclInter = 0;
  int qformCode = 0, sformCode = 0;
  double quatern[3]{};                  // b, c, d
  double qoffset[3]{};
  double srow[3][4]{};
  std::string descrip;
};

// Parses and validates a header from the first bytes of the (decompressed) file.
NiftiHeader parseNiftiHeader(const unsigned char* bytes, std::size_t size, const std::string& file);
// Reads the header of a .nii / .nii.gz (also a .hdr of a pair) and validates it.
NiftiHeader readNiftiHeader(const std::filesystem::path& path);

// The qform / sform matrices as the NIfTI-1 standard defines them (RAS+ mm).
Mat4 niftiQform(const NiftiHeader& h);
Mat4 niftiSform(const NiftiHeader& h);
// The standard's choice: sform when sform_code > 0, else qform when qform_code > 0, else
// "method 1" (pixdim scaling only). `source` receives "sform", "qform" or "pixdim".
Mat4 niftiWorldFromVoxel(const NiftiHeader& h, const std::string& file, std::string* source);

// Total bytes the voxel data needs after vox_offset.
std::uint64_t niftiDataBytes(const NiftiHeader& h);
// Checks that the (decompressed) file holds vox_offset + data bytes; InputError otherwise.
void checkNiftiDataSize(const NiftiHeader& h, const std::filesystem::path& path);

// Writes NIfTI-1 (.nii or .nii.gz by extension): sform = worldFromVoxel exactly, qform its
// closest rigid+scale form, both with code `xformCode`, scl_* = the volume's rescale. Not atomic
// by itself (callers use writeAtomically).
void writeNifti1(const Volume& v, const std::filesystem::path& path, bool gzip, int xformCode);

}  // namespace ll::io::detail
