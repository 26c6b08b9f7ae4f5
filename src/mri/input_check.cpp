#include "mri/input_check.hpp"

#include <cmath>

#include "core/error.hpp"

namespace ll::mri {

void checkMriInput(const Volume& vol, const std::string& file, const Sinks& sinks) {
  const Dims d = vol.dims();
  const std::string dimsText = std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
  if (d.x <= 1 || d.y <= 1 || d.z <= 1)
    throw InputError(file, "dims", "expected a 3-D volume, got " + dimsText);
  if (d.x < kMinSide || d.y < kMinSide || d.z < kMinSide)
    throw InputError(file, "dims", "expected at least " + std::to_string(kMinSide) + " voxels a side, got " + dimsText);
  const Vec3 sp = vol.spacing();
  if (!(sp.x > 0 && sp.y > 0 && sp.z > 0) || !std::isfinite(sp.x + sp.y + sp.z))
    throw InputError(file, "spacing", "expected positive finite voxel sizes");
  std::uint64_t nan = vol.nanCount();
  if (vol.type() == VoxelType::Float32) {  // count here too: NaN and Inf both make the run meaningless
    nan = 0;
    const float* p = vol.dataAs<float>();
    for (std::int64_t n = 0; n < vol.voxelCount(); ++n) nan += !std::isfinite(p[n]);
  }
  if (nan > 0)
    throw InputError(file, "data", "expected finite intensities, found " + std::to_string(nan) + " NaN/Inf voxels");
  const ValueRange r = vol.valueRange();
  if (!std::isfinite(r.min) || !std::isfinite(r.max))
    throw InputError(file, "data", "expected finite intensities");
  if (r.min == 0 && r.max == 0) throw InputError(file, "data", "the volume is all zeros");
  if (r.min == r.max) throw InputError(file, "data", "the volume is constant (" + std::to_string(r.min) + ")");
  // CT in Hounsfield units: air at about -1000 and bone up to +1000 or more.
  if (r.min <= -500 && r.max >= 300)
    sinks.warn(file + ": the intensities (" + std::to_string(int(r.min)) + " .. " + std::to_string(int(r.max)) +
               ") look like a CT in Hounsfield units; `layerlens mri` expects a T1-weighted MRI");
  else if (r.min < 0)
    sinks.warn(file + ": negative intensities (min " + std::to_string(r.min) + "); treating them as background");
}

}  // namespace ll::mri
