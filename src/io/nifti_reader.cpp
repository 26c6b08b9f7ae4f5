// NIfTI-1/2 through the reference library, nifti_clib (Debian libnifti2-dev): .nii, .nii.gz,
// .hdr/.img and .hdr.gz/.img.gz, either byte order, every scalar type, one 3-D frame of a 4-D file.
// The geometry is nibabel's (niftiWorldFromVoxel), the values are what nibabel's get_fdata() gives
// (stored values plus the rescale on the Volume).
#include <nifti2_io.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "io/file_type.hpp"
#include "io/formats.hpp"
#include "io/nifti_header.hpp"

namespace ll::io::detail {

namespace fs = std::filesystem;

namespace {

struct NimFree {
  void operator()(nifti_image* p) const { nifti_image_free(p); }
};
struct ZnzClose {
  void operator()(znzptr* f) const {
    znzFile z = f;
    znzclose(z);
  }
};

// Reads `bytes` bytes into dst from the open stream; returns how many it got.
std::uint64_t readFully(znzFile f, void* dst, std::uint64_t bytes) {
  auto* p = static_cast<unsigned char*>(dst);
  std::uint64_t got = 0;
  while (got < bytes) {
    const std::size_t chunk = std::size_t(std::min<std::uint64_t>(bytes - got, std::uint64_t(1) << 28));
    const std::size_t n = znzread(p + got, 1, chunk, f);
    got += n;
    if (n < chunk) break;
  }
  return got;
}

}  // namespace

Volume readNifti(const fs::path& path, const ReadOptions& opt) {
  quietNiftiLib();
  const NiftiHeader h = readNiftiHeader(path);
  const fs::path hdrPath = niftiHeaderPath(path);
  const std::string file = path.string();

  // Frame first: a bad --frame is the user's to fix, whatever else the file holds.
  const std::int64_t frames = h.frames();
  checkFrame(opt.frame, frames, file);

  std::string source;
  const Mat4 worldFromVoxel = niftiWorldFromVoxel(h, file, &source);
  checkAffine(worldFromVoxel, file,
              source == "sform" ? "srow_x/y/z" : (source == "pixdim" ? "pixdim" : "quatern/pixdim"));
  const Dims dims{h.dim[1], h.dim[2], h.dim[3]};
  VoxelType native;
  const bool isNat = isNative(h.fileType, &native);
  // Refuse before anything allocates: the Volume, and for converted types the file's buffer too.
  checkVolumeSize(dims, isNat ? native : VoxelType::Float32, opt.memoryCap, file);
  const std::uint64_t frameBytes = niftiFrameBytes(h);
  if (!isNat && frameBytes > opt.memoryCap)
    throw InputError(file, "dims",
                     "expected at most the memory cap of " + std::to_string(opt.memoryCap) +
                         " bytes, the file's " + fileTypeName(h.fileType) + " frame needs " +
                         std::to_string(frameBytes));

  // nifti_clib validates the header its own way and names the data file (.img beside a .hdr, the
  // .nii itself) and where the voxels start.
  std::unique_ptr<nifti_image, NimFree> nim(nifti_image_read(hdrPath.string().c_str(), 0));
  if (!nim || !nim->iname)
    throw InputError(
        file, "header",
        "expected a header the NIfTI reference library (nifti_clib) accepts, it refused this one");
  if (nim->nbyper != int(fileTypeSize(h.fileType)) || nim->nx != h.dim[1] || nim->ny != h.dim[2] ||
      nim->nz != h.dim[3])
    throw InputError(file, "header", "expected nifti_clib and our header read to agree on dims and type");
  const fs::path dataPath = nim->iname;
  const auto offset = std::uint64_t(nim->iname_offset);
  checkNiftiDataSize(h, dataPath, offset);

  // The voxels of frame opt.frame, read through nifti_clib's znz stream (plain or gzip) from the
  // offset the header gives. Not nifti_read_collapsed_image: its nifti_read_buffer replaces NaN and
  // infinity by 0 in float data (checked with nifti_clib 3.0.1), which nibabel and we keep.
  std::unique_ptr<znzptr, ZnzClose> fp(
      znzopen(dataPath.string().c_str(), "rb", nifti_is_gzfile(dataPath.string().c_str())));
  if (!fp) throw InputError(dataPath.string(), "path", "expected a readable data file, cannot open it");
  const std::uint64_t start = offset + std::uint64_t(opt.frame) * frameBytes;
  if (znzseek(fp.get(), znz_off_t(start), SEEK_SET) < 0)
    throw InputError(dataPath.string(), "data size",
                     "expected voxel data from byte " + std::to_string(start) + ", cannot seek there");
  const bool swap = nim->byteorder != nifti_short_order();
  const auto count = std::size_t(dims.count());
  auto shortRead = [&](std::uint64_t got) {
    std::ostringstream os;
    os << "expected " << frameBytes << " bytes of frame " << opt.frame << " from byte " << start << ", read "
       << got << " (truncated?)";
    return InputError(dataPath.string(), "data size", os.str());
  };
  Volume v;
  if (isNat) {
    v = Volume(dims, native, worldFromVoxel, opt.memoryCap);
    const std::uint64_t got = readFully(fp.get(), v.data(), frameBytes);
    if (got != frameBytes) throw shortRead(got);
    if (swap) nifti_swap_Nbytes(std::int64_t(count), int(fileTypeSize(h.fileType)), v.data());
  } else {
    std::vector<unsigned char> buf(frameBytes);
    const std::uint64_t got = readFully(fp.get(), buf.data(), frameBytes);
    if (got != frameBytes) throw shortRead(got);
    if (swap) nifti_swap_Nbytes(std::int64_t(count), int(fileTypeSize(h.fileType)), buf.data());
    const VoxelType vt = chooseVolumeType(h.fileType, buf.data(), count);
    v = Volume(dims, vt, worldFromVoxel, opt.memoryCap);
    convertBuffer(buf.data(), h.fileType, v.data(), vt, count, false);
  }

  // scl_slope / scl_inter as nibabel reads them: a slope of 0 or NaN/inf means no scaling (the
  // intercept is then ignored); a valid slope with a non-finite intercept is an error.
  double slope = h.sclSlope, inter = h.sclInter;
  if (!std::isfinite(slope) || slope == 0.0) {
    slope = 1.0;
    inter = 0.0;
  } else if (!std::isfinite(inter)) {
    throw InputError(file, "scl_inter",
                     "expected a finite intercept next to scl_slope " + std::to_string(slope) + ", got " +
                         std::to_string(inter));
  }
  v.setRescale(slope, inter);

  v.meta()["format"] = h.version == 2 ? "nifti2" : "nifti1";
  v.meta()["stored_as"] = fileTypeName(h.fileType);
  v.meta()["geometry_source"] = source;
  v.meta()["nifti_qform_code"] = std::to_string(h.qformCode);
  v.meta()["nifti_sform_code"] = std::to_string(h.sformCode);
  v.meta()["xform_code"] =
      std::to_string(source == "sform" ? h.sformCode : (source == "pixdim" ? 0 : h.qformCode));
  if (h.dim[0] >= 4) {
    v.meta()["frames"] = std::to_string(frames);
    v.meta()["frame"] = std::to_string(opt.frame);
  }
  if (!h.descrip.empty()) v.meta()["description"] = h.descrip;
  bakeIntegerRescale(v);
  return v;
}

}  // namespace ll::io::detail
