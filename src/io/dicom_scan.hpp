#pragma once
// A cheap walk over a DICOM file's data elements before GDCM parses it. GDCM allocates an
// element's declared length before it reads (a corrupt length of 1.5 GB found by fuzz_dicom made
// it try), and Debian builds it with asserts, which abort the process on a corrupt file meta
// information (group 0002). GDCM has no option to bound that allocation or to turn the asserts
// into errors; hence this walk, which follows the file the way GDCM will.
#include <cstdint>
#include <filesystem>

namespace ll::io {

// Throws InputError(file, "DICOM element (gggg,eeee)" or "DICOM file meta information", ...) for
// what is not a well-formed data set GDCM reads in one pass: a group 0002 that GDCM would assert
// on (a sequence, an undefined length or an unknown VR in it, a file ending inside or right after
// it); an element header cut by the end of the file, an unknown VR in explicit VR, a length past
// the end of the file or of the sequence or item holding it, or not a multiple of its VR's value
// size; items outside sequences, elements directly in a sequence, a sequence or item not closed;
// the VR of an element GDCM reads through gdcm::Attribute not the dictionary's; and image-module
// values GDCM asserts on (SamplesPerPixel, BitsAllocated / BitsStored / HighBit /
// PixelRepresentation, NumberOfFrames 0, a zero RescaleSlope, an ACR-NEMA Recognition Code).
// Pixel data past the end of the file goes on to the frame reader (its message names both byte
// counts) unless it declares more than `memoryCap` bytes, which GDCM would allocate first.
// Little and big endian, explicit and implicit VR, with or without a preamble, as GDCM guesses
// them. Files GDCM would not read as DICOM, and a deflated data set, are left to GDCM.
void checkDicomElementLengths(const std::filesystem::path& file, std::uint64_t memoryCap);

}  // namespace ll::io
