// NIfTI-1/2 through ITK, with the geometry chosen by the standard from our own header read.
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "io/file_type.hpp"
#include "io/formats.hpp"
#include "io/itk_volume_io.hpp"
#include "io/nifti_header.hpp"

namespace ll::io::detail {

namespace fs = std::filesystem;

static double maxAbsDiff(const Mat4& a, const Mat4& b) {
  double d = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) d = std::max(d, std::fabs(a.m[r][c] - b.m[r][c]));
  return d;
}

Volume readNifti(const fs::path& path, const ReadOptions& opt) {
  const std::string file = path.string();
  const NiftiHeader h = readNiftiHeader(path);
  std::string source;
  const Mat4 standard = niftiWorldFromVoxel(h, file, &source);
  checkAffine(standard, file, source == "sform" ? "srow_x/y/z" : (source == "pixdim" ? "pixdim" : "quatern/pixdim"));
  const Dims dims{h.dim[1], h.dim[2], h.dim[3]};
  VoxelType native;
  checkVolumeSize(dims, isNative(h.fileType, &native) ? native : VoxelType::Float32, opt.memoryCap, file);
  checkNiftiDataSize(h, path);

  ItkRead r = readWithItk(path, ItkFormat::Nifti, opt.memoryCap);
  Volume& v = r.volume;
  if (!(v.dims() == dims))
    throw InputError(file, "dim", "ITK and the header disagree on the dimensions");
  double slope = h.sclSlope, inter = h.sclInter;
  const bool scaled = std::isfinite(slope) && slope != 0.0 && std::isfinite(inter) && !(slope == 1.0 && inter == 0.0);
  if (!scaled) { slope = 1.0; inter = 0.0; }
  const bool small = h.fileType == FileType::UInt8 || h.fileType == FileType::Int8 || h.fileType == FileType::Int16 ||
                     h.fileType == FileType::UInt16;
  if (scaled && v.type() == VoxelType::Float32) {
    // ITK 5.2 applies scl_* itself and hands out float real values (checked: int16 with slope 2,
    // intercept 10 reads back as float 10, 12, ...; a float32 file is scaled too). For 8/16-bit files the stored
    // integers come back exactly as round((real - inter) / slope) (float32 holds them with room
    // to spare), so we restore them and keep the rescale on the Volume instead.
    if (small) {
      VoxelType t = h.fileType == FileType::UInt8 ? VoxelType::UInt8
                    : h.fileType == FileType::UInt16 ? VoxelType::UInt16 : VoxelType::Int16;
      Volume back(v.dims(), t, v.worldFromVoxel(), opt.memoryCap);
      const float* src = v.dataAs<float>();
      dispatchVoxelType(t, [&](auto tag) {
        using T = decltype(tag);
        T* d = static_cast<T*>(back.data());
        for (std::int64_t i = 0; i < v.voxelCount(); ++i) d[i] = T(std::lround((double(src[i]) - inter) / slope));
      });
      back.meta() = v.meta();
      v = std::move(back);
      v.setRescale(slope, inter);
    } else {
      v.setRescale(1.0, 0.0);  // real values already; int32/float data rescaled by ITK stay float32
      v.meta()["rescale_applied"] = "scl_slope/scl_inter applied by ITK into float32 voxels";
    }
  } else {
    v.setRescale(slope, inter);
  }

  // Geometry: the NIfTI standard (sform if sform_code > 0, else qform, else pixdim); ITK's
  // reading is kept when it agrees and replaced (and noted) when it does not.
  const double tol = 1e-3 * std::max(1.0, std::max(std::fabs(standard.m[0][3]), std::fabs(standard.m[1][3])));
  const double diff = maxAbsDiff(v.worldFromVoxel(), standard);
  if (diff > tol) {
    std::ostringstream os;
    os << "ITK's geometry differed from the " << source << " by up to " << diff << " mm; the " << source << " is used";
    v.meta()["geometry_note"] = os.str();
  }
  v.setWorldFromVoxel(standard);
  v.meta()["format"] = h.version == 2 ? "nifti2" : "nifti1";
  v.meta()["stored_as"] = fileTypeName(h.fileType);
  v.meta()["geometry_source"] = source;
  v.meta()["nifti_qform_code"] = std::to_string(h.qformCode);
  v.meta()["nifti_sform_code"] = std::to_string(h.sformCode);
  v.meta()["xform_code"] = std::to_string(source == "sform" ? h.sformCode : (source == "pixdim" ? 0 : h.qformCode));
  if (!h.descrip.empty()) v.meta()["description"] = h.descrip;
  bakeIntegerRescale(v);
  return std::move(v);
}

}  // namespace ll::io::detail
