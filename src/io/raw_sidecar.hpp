#pragma once
// The JSON sidecar of a RAW volume ("x.raw.json" or "x.json"); schema in docs/io.md.
//
//   {"dims": [64, 64, 93], "type": "int16", "endianness": "little", "spacing": [3.2, 3.2, 1.5],
//    "header_bytes": 0, "affine": [[...], [...], [...], [0, 0, 0, 1]],
//    "rescale": {"slope": 1, "intercept": 0}, "data_file": "x.raw"}
//
// dims and type are required; affine (RAS+ mm, 4x4 or 3x4 row-major, voxel centre to world) wins
// over spacing and must agree with it when both are given.
#include <string>
#include <string_view>

#include "io/volume_io.hpp"

namespace ll::io {

struct RawSidecar {
  RawGeometry geometry;
  double slope = 1.0, intercept = 0.0;
  std::string dataFile;  // relative to the sidecar's folder; empty = the sidecar's own RAW
};

// Parses and validates sidecar text. Every problem is an InputError(file, field, expectation).
RawSidecar parseRawSidecar(std::string_view json, const std::string& file);

// The sidecar text writeVolume(.raw) writes for a volume.
std::string makeRawSidecar(const Volume& v, const std::string& dataFile);

}  // namespace ll::io
