#pragma once
// NIfTI-1/2 header facts, the geometry choice, and the NIfTI-1 writer.
//
// The reference library (nifti_clib, Debian libnifti2-dev) finds the files (.nii, .nii.gz,
// .hdr/.img, .hdr.gz/.img.gz), computes the qform from the quaternion and the quaternion for the
// writer, and reads the voxels (nifti_reader.cpp). The raw header fields are parsed here as well
// because nifti_clib reports a bad header only as text on stderr and a NULL: to name the field and
// what was expected (ll::InputError) we need the raw values, including the NaNs it maps to 0.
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
  std::array<std::int64_t, 8> dim{};    // dim[0] = rank; dims past the rank are 1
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
  bool pair = false;                    // magic "ni1"/"ni2": the voxels are in a separate .img
  // 3-D volumes in the file: dim[4] when the rank is 4 or more, else 1 (dim[5..7] must be 1).
  std::int64_t frames() const { return dim[0] >= 4 ? dim[4] : 1; }
};

// nifti_clib prints its complaints on stderr; ours are typed errors. Sets the library's own
// process-wide debug level to 0, once; every use of nifti_clib calls it first.
void quietNiftiLib();

// Parses and validates a header from the first bytes of the (decompressed) file.
NiftiHeader parseNiftiHeader(const unsigned char* bytes, std::size_t size, const std::string& file);
// Reads the header of a .nii / .nii.gz / .hdr / .hdr.gz (or the .hdr of a given .img / .img.gz)
// and validates it.
NiftiHeader readNiftiHeader(const std::filesystem::path& path);
// The header file of a NIfTI path: itself, or for a .img / .img.gz the .hdr / .hdr.gz beside it
// (nifti_clib's nifti_findhdrname). Empty when there is none.
std::filesystem::path niftiHeaderPath(const std::filesystem::path& path);

// The qform / sform matrices as the NIfTI-1 standard defines them (RAS+ mm).
Mat4 niftiQform(const NiftiHeader& h);
Mat4 niftiSform(const NiftiHeader& h);
// Whether the affine's columns are not orthogonal (any pair's |cos| > 1e-3).
bool isSheared(const Mat4& worldFromVoxel);
// nibabel's affine for a header with neither form (AnalyzeHeader.get_base_affine): pixdim
// scaling, x flipped (radiological), the centre of the voxel grid at the origin.
Mat4 niftiBaseAffine(const NiftiHeader& h);
// The one geometry choice, nibabel's (img.affine): sform when sform_code > 0, else qform when
// qform_code > 0, else niftiBaseAffine; with one exception (docs/io.md): a sheared sform next to a
// valid qform (qform_code > 0) gives the qform. `source` receives "sform", "qform",
// "qform (sform is sheared)" or "pixdim".
Mat4 niftiWorldFromVoxel(const NiftiHeader& h, const std::string& file, std::string* source);

// Bytes of one 3-D frame, and of all the voxel data after vox_offset.
std::uint64_t niftiFrameBytes(const NiftiHeader& h);
std::uint64_t niftiDataBytes(const NiftiHeader& h);
// Checks that the (decompressed) data file holds offset + niftiDataBytes(h) bytes; InputError
// with the expected and the actual byte counts otherwise.
void checkNiftiDataSize(const NiftiHeader& h, const std::filesystem::path& dataPath, std::uint64_t offset);

// Writes NIfTI-1 (.nii or .nii.gz by extension): sform = worldFromVoxel exactly, qform its
// closest rigid+scale form, both with code `xformCode`, scl_* = the volume's rescale. Not atomic
// by itself (callers use writeAtomically).
void writeNifti1(const Volume& v, const std::filesystem::path& path, bool gzip, int xformCode);

}  // namespace ll::io::detail
