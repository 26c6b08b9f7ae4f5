// readVolume / writeVolume: pick the format from the path, then hand over to one reader/writer.
#include "io/volume_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/formats.hpp"
#include "io/itk_volume_io.hpp"
#include "io/nifti_header.hpp"

namespace ll::io {

namespace fs = std::filesystem;
using namespace detail;

namespace detail {

std::string fullExtension(const fs::path& p) {
  std::string name = p.filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  for (const char* two : {".nii.gz", ".raw.gz", ".img.gz", ".hdr.gz"}) {
    const std::size_t n = std::strlen(two);
    if (name.size() > n && name.compare(name.size() - n, n, two) == 0) return two;
  }
  const auto dot = name.rfind('.');
  if (dot == std::string::npos || dot == 0) return "";
  return name.substr(dot);
}

}  // namespace detail

namespace {

std::string sniff(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  char b[352] = {};
  f.read(b, sizeof(b));
  const auto n = std::size_t(f.gcount());
  if (n >= 4 && std::memcmp(b, "NRRD", 4) == 0) return "nrrd";
  if (n >= 132 && std::memcmp(b + 128, "DICM", 4) == 0) return "dicom";
  if (n >= 348 && (std::memcmp(b + 344, "n+1", 3) == 0 || std::memcmp(b + 344, "ni1", 3) == 0)) return "nifti";
  if (n >= 8 && (std::memcmp(b + 4, "n+2", 3) == 0 || std::memcmp(b + 4, "ni2", 3) == 0)) return "nifti";
  if (n >= 2 && (unsigned char)b[0] == 0x1f && (unsigned char)b[1] == 0x8b) return "gzip";
  return "";
}

}  // namespace

std::string detectFormat(const fs::path& path, const ReadOptions& opt) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return opt.raw ? "raw-slices" : "dicom";
  const std::string ext = fullExtension(path);
  if (ext == ".nii" || ext == ".nii.gz" || ext == ".hdr" || ext == ".hdr.gz") return "nifti";
  // The .img of a NIfTI pair, when its .hdr (or .hdr.gz) is beside it; else a headerless RAW.
  if (!opt.raw && (ext == ".img" || ext == ".img.gz")) {
    const fs::path hdr = niftiHeaderPath(path);
    if (!hdr.empty() && hdr != path && (sniff(hdr) == "nifti" || fullExtension(hdr) == ".hdr.gz")) return "nifti";
  }
  if (ext == ".nrrd" || ext == ".nhdr") return "nrrd";
  if (ext == ".mha" || ext == ".mhd") return "metaimage";
  if (ext == ".inv3") return "inv3";
  if (ext == ".dcm" || ext == ".ima") return "dicom";
  if (opt.raw || ext == ".raw" || ext == ".bin" || ext == ".img") return "raw";
  const std::string s = sniff(path);
  if (s == "nrrd" || s == "dicom" || s == "nifti") return s;
  if (s == "gzip") return "inv3";  // a gzip'd tar is the only other gzip container we read
  return "";
}

Volume readVolume(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(file, "path", "expected an existing file or folder, it does not exist");
  if (!fs::is_directory(path, ec) && access(file.c_str(), R_OK) != 0)
    throw InputError(file, "path", "expected a readable file, permission denied");
  const std::string fmt = detectFormat(path, options);
  Volume v;
  if (fmt == "nifti") v = readNifti(path, options);
  else if (fmt == "nrrd" || fmt == "metaimage") v = readItkFile(path, fmt, options);
  else if (fmt == "dicom") v = readDicom(path, options);
  else if (fmt == "raw") v = readRaw(path, options);
  else if (fmt == "raw-slices") v = readRawSliceFolder(path, options);
  else if (fmt == "inv3") v = readInv3(path, options);
  else
    throw InputError(file, "format",
                     "expected .nii/.nii.gz, .nrrd/.nhdr, .mha/.mhd, .inv3, .raw (+ .json sidecar or --raw-* "
                     "geometry), a DICOM file or a DICOM folder");
  // Readers of formats without a frame axis leave meta "frames" unset: they hold one frame.
  if (options.frame != 0 && v.meta().count("frames") == 0) checkFrame(options.frame, 1, file);
  v.meta()["path"] = file;
  return v;
}

void writeVolume(const Volume& volume, const fs::path& path) {
  if (volume.empty()) throw InputError(path.string(), "volume", "expected a non-empty volume to write");
  const std::string ext = fullExtension(path);
  if (ext == ".nii" || ext == ".nii.gz") {
    int code = 1;
    if (auto it = volume.meta().find("xform_code"); it != volume.meta().end()) {
      try { code = std::stoi(it->second); } catch (...) { code = 1; }
      if (code <= 0 || code > 5) code = 1;
    }
    writeAtomically(path, [&](const fs::path& tmp) { writeNifti1(volume, tmp, ext == ".nii.gz", code); });
    return;
  }
  if (ext == ".raw") {
    writeRaw(volume, path);
    return;
  }
  if (ext == ".nrrd" || ext == ".mha") {
    // ITK picks its behaviour from the file name, so write under the real name in a private
    // temporary folder next to the target, then rename into place.
    const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    fs::create_directories(dir);
    removeStaleTemporaries(dir);
    const fs::path tmpDir = temporaryPathFor(dir / path.filename());
    fs::create_directories(tmpDir);
    try {
      writeWithItk(volume, tmpDir / path.filename(), ext == ".nrrd" ? ItkFormat::Nrrd : ItkFormat::Meta);
      fs::rename(tmpDir / path.filename(), path);
    } catch (...) {
      fs::remove_all(tmpDir);
      throw;
    }
    fs::remove_all(tmpDir);
    return;
  }
  throw InputError(path.string(), "output format", "expected .nii.gz, .nii, .raw (+ .raw.json sidecar), .nrrd or .mha");
}

}  // namespace ll::io
