#pragma once
// A cheap walk over a DICOM file's data elements before GDCM parses it: an element that declares
// more bytes than the file holds is refused with an InputError naming the tag. GDCM allocates the
// declared length before it reads (a corrupt length of 1.5 GB found by fuzz_dicom made it try),
// so the check has to come first. GDCM has no option to bound that allocation; hence this walk.
#include <filesystem>

namespace ll::io {

// Throws InputError(file, "DICOM element (gggg,eeee)", ...) for a declared length past the end of
// the file. Files that are not DICOM, or parts it cannot follow (big-endian or deflated transfer
// syntaxes, encapsulated pixel data), are left to GDCM.
void checkDicomElementLengths(const std::filesystem::path& file);

}  // namespace ll::io
