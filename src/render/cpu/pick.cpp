// CpuRenderer::firstVisiblePoint: one ray through the kernel's pick routine (render/kernel/pick.hpp)
// with the classifier and sampler the frame's tiles would use (tiles_impl.hpp's choice, minus
// the gradient samplers: picking needs values only).
#include <cmath>

#include "render/cpu/cpu_renderer.hpp"
#include "render/cpu/tile_job.hpp"
#include "render/kernel/pick.hpp"

namespace ll::render {

std::optional<Vec3> CpuRenderer::firstVisiblePoint(const Camera& camera, const Mat4& worldFromModel,
                                                   const RenderSettings& settings, double px, double py) {
  RenderSettings s = settings;
  s.downsample = 1;
  s.jitter = false;
  s.shading = false;  // values only: no gradient grid is built for a click
  detail::TileJob job;
  prepareJob(camera, worldFromModel, s, job);
  const int x = int(std::floor(px)), y = int(std::floor(py));
  if (x < 0 || y < 0 || x >= camera.width || y >= camera.height) return std::nullopt;
  const RayContext ray = makeRay(job.frame, x, y);
  float t = 0.f;
  bool hit = false;
  dispatchVoxelType(job.volume.type, [&](auto tag) {
    using T = decltype(tag);
    const GridShape shape{job.volume.nx, job.volume.ny, job.volume.nz};
    const TrilinearSampler<T> base{static_cast<const T*>(job.volume.data), shape, job.volume.slope,
                                   job.volume.intercept, job.modelGradFromVoxelGrad};
    auto march = [&](const auto& sampler) {
      hit = job.useLens ? firstVisibleSample(job.frame, sampler, job.lens, ray, t)
                        : firstVisibleSample(job.frame, sampler, job.classifier, ray, t);
    };
    if (job.labelAware) march(LabeledSampler<T, TrilinearSampler<T>>{base, job.labels});
    else march(base);
  });
  if (!hit) return std::nullopt;
  // The hit in voxel space, then in the volume's own world frame (before the model pose).
  const Vec3f voxel = ray.originVoxel + ray.dirVoxel * t;
  return geometry_.worldFromVoxel.transformPoint(Vec3(voxel));
}

}  // namespace ll::render
