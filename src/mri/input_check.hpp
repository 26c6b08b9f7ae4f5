#pragma once
// Checks that a volume can be a T1 MRI for `layerlens mri`: 3-D, at least 16 voxels a side,
// finite, not empty, not constant. A CT (Hounsfield-unit range) only warns.
#include <string>

#include "core/progress.hpp"
#include "core/volume.hpp"

namespace ll::mri {

constexpr std::int64_t kMinSide = 16;

// Throws InputError(file, field, ...) on unusable input; warnings go to sinks.
void checkMriInput(const Volume& volume, const std::string& file, const Sinks& sinks);

}  // namespace ll::mri
