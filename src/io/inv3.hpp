#pragma once
// InVesalius 3 projects (.inv3): a gzip'd tar holding main.plist (shape, spacing, dtype,
// modality) and matrix.dat (the raw voxels, x fastest). Read through libarchive.
//
// Geometry: InVesalius stores no patient axes. Like the project's NIfTI twin we place the
// volume as LAS (i -> left, j -> anterior, k -> superior: DICOM column order, anatomy checked on
// the Cranium sample) with the centre of the voxel grid at the world origin.
#include <cstddef>
#include <string>

#include "core/volume.hpp"
#include "io/volume_io.hpp"

namespace ll::io {

// Reads a whole .inv3 held in memory (what the fuzzer drives; readVolume streams the file).
Volume readInv3Memory(const void* data, std::size_t size, const std::string& name, const ReadOptions& options = {});

}  // namespace ll::io
