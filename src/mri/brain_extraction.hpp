#pragma once
// Brain extraction with a deformable surface, after Smith, "Fast robust automated brain
// extraction", Human Brain Mapping 17:143-155 (2002) -- implemented from the paper.
//
// A tessellated sphere starts inside the brain (at the head's centre of gravity, radius half
// the head's equivalent radius) and moves each vertex by three forces per iteration:
//   u1 = 0.5 s_t                         tangential: keeps vertices evenly spaced
//   u2 = f2(1/r) s_n                     smoothness: curvature-dependent pull along the normal
//   u3 = 0.05 f3 l n                     intensity: out while the voxels under it look like
//                                        brain, in once they look like the dark CSF/skull gap
// with f3 = 2 (Imin - tl) / (Imax - t2), tl = (Imax - t2) bt + t2 and Imin / Imax the
// min / max of the profile 20 / 10 mm inward along the normal. If the final surface crosses
// itself the run is repeated with a stiffer surface. Work is in grid millimetres, so 2 mm
// and 0.88 mm inputs behave alike.
#include <optional>

#include "core/progress.hpp"
#include "mri/grid.hpp"
#include "mri/sphere_mesh.hpp"

namespace ll::mri {

struct BrainExtractionOptions {
  double fractionalThreshold = 0.5;  // BET -f: smaller gives larger brain estimates
  double verticalGradient = 0.0;     // BET -g: positive gives larger brain at the bottom, smaller at top
  std::optional<Vec3> centreVoxel;   // BET -c: initial centre (voxel indices)
  int subdivisions = 4;              // icosphere level: 2562 vertices, as in Smith 2002
  int iterations = 1000;
  // The edge threshold (default): the surface stops where the intensity is a fraction f of the
  // way from the background threshold t up to Imax = min(tm, local maximum within 10 mm
  // inward), instead of the paper's f of the way from t2. It puts the edge at the brain/CSF
  // transition rather than out in the CSF (docs/mri.md has the numbers). false: the paper's
  // threshold only.
  bool edgeThreshold = true;
  // With the edge threshold: mask voxels under that threshold (with Imax = tm) and reachable
  // from outside through such voxels are removed down to this depth (the CSF the smooth
  // surface bridges in sulcal openings and the fissure). 0 = off.
  double edgePeelMm = 6.0;
  // When the edge-threshold surface folds through itself even stiffened, the paper's surface
  // is run instead and refined for this many iterations with the edge threshold.
  int refineIterations = 300;
  int recentrePasses = 1;            // like BET -R: rerun from the centre of the found brain
  int threads = 0;
};

struct BrainExtractionResult {
  MaskGrid mask;
  SurfaceMesh surface;  // final surface, grid mm
  Vec3 centreMm{};      // the centre the last pass started from
  double radiusMm = 0, t2 = 0, t98 = 0, t = 0, tm = 0;
  int passes = 0;            // surface runs done (re-centring, stiffening retries, refinement)
  bool refined = false;      // the edge refinement was applied (it is dropped if it folds the surface)
  bool selfIntersecting = false;  // still self-intersecting after the retries
};

// image: real intensities; superiorMm: unit "superior" direction in grid mm (from the
// input's worldFromVoxel), used by the vertical gradient and the long-neck guard.
BrainExtractionResult extractBrain(const FloatGrid& image, Vec3 superiorMm, const BrainExtractionOptions& options,
                                   const Sinks& sinks = {});

// The unit superior (+S) direction in grid mm for a RAS+ worldFromVoxel.
Vec3 superiorInGridMm(const Mat4& worldFromVoxel);

}  // namespace ll::mri
