#pragma once
// Reading NRRD and MetaImage through ITK's ImageIO classes (internal to ll::io).
// ITK's physical space is LPS; the Volume returned is RAS+ (first two rows negated).
#include <filesystem>
#include <string>

#include "core/volume.hpp"

namespace ll::io::detail {

enum class ItkFormat { Nrrd, Meta, Dicom };

struct ItkRead {
  Volume volume;          // stored type (converted where needed), geometry in RAS+
  std::string fileType;   // the type the file stores ("int16", "float64", ...)
  std::int64_t frames = 0;  // the 4th axis' length of a 4-D image, 0 for 2-D/3-D
};

// Reads one image file (of a 4-D one, the 3-D volume `frame`). Translates itk::ExceptionObject
// into ll::InputError naming the file; refuses (before allocating) images over memoryCap (a 4-D
// image is read whole, then the frame copied out), with more than one component, or 5-D+.
ItkRead readWithItk(const std::filesystem::path& path, ItkFormat format, std::uint64_t memoryCap, int frame = 0);

// Writes NRRD / MetaImage through ITK (world converted back to LPS; the direction must be
// orthonormal up to scale). Not atomic by itself.
void writeWithItk(const Volume& v, const std::filesystem::path& path, ItkFormat format);

}  // namespace ll::io::detail
