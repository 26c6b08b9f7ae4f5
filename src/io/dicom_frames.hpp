#pragma once
// One DICOM file as slices (internal to ll::io): a single-frame image is one slice, a multi-frame
// object (enhanced MR/CT, RT Dose, ...) one slice per frame with the frame's own geometry and
// rescale. dicom_series.cpp stacks the slices of a series (or of one multi-frame file) into a
// volume. No ITK or GDCM types here, so both translation units stay independent.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "io/volume_io.hpp"

namespace ll::io::detail {

struct DicomSlice {
  std::string file;
  Vec3 ipp;               // LPS mm, centre of the first pixel
  Vec3 row, col;          // LPS direction cosines (+i, +j)
  double dx = 1, dy = 1;  // pixel spacing along row / column
  double thickness = 1;   // z spacing used when the volume has a single slice
  std::int64_t nx = 0, ny = 0;
  std::vector<float> pixels;  // rescaled (HU for CT, Gy for RT Dose)
  std::string modality, description, seriesUid;
  // Multi-frame objects: the frame's 0-based index in its file and the key that orders frames
  // sharing a position into stacks (TemporalPositionIndex where the file has one, else the index).
  std::int64_t frameIndex = 0;
  double stackKey = 0;
};

// What one file said about itself beyond its slices (multi-frame objects only).
struct DicomFileInfo {
  std::int64_t frames = 1;     // NumberOfFrames
  std::string geometrySource;  // where the per-frame geometry came from
  std::string rescaleSource;   // where the per-frame rescale came from
};

// Reads one DICOM file with GDCM. wantPixels = false reads the header only (series listings).
// Refuses colour images, truncated pixel data (fewer bytes than rows x columns x frames x
// samples x BitsAllocated / 8) and pixel data GDCM cannot decode, each with an InputError.
std::vector<DicomSlice> readDicomFile(const std::string& file, std::uint64_t memoryCap, bool wantPixels,
                                      DicomFileInfo* info = nullptr);

// The frames of one multi-frame object that share a position form stacks (temporal positions,
// b-values, echoes); keeps stack `frame` of them (0-based, ordered by stackKey) and returns the
// number of stacks. One frame per position gives 1 stack. Throws InputError(where, "--frame") for
// a frame past the count and InputError(where, "ImagePositionPatient") for unequal stacks.
int selectDicomStack(std::vector<DicomSlice>& slices, const std::string& where, int frame);

}  // namespace ll::io::detail
