#pragma once
// Backend-neutral render parameters shared by the CPU and CUDA renderers and the viewer.
//
// Frames (DESIGN.md "Coordinates have names"):
//   voxel  - continuous voxel indices; voxel (i,j,k) is the centre of voxel i,j,k. The rendered
//            box spans voxel centres [0, n-1] on each axis (as VTK's point data).
//   model  - the volume's own world (RAS+ mm): model = volume.worldFromVoxel() * voxel. Oblique
//            or flipped (LAS, LPS) volumes are handled here: rays are taken into voxel space.
//   world  - RAS+ mm where the camera lives: world = worldFromModel * model. worldFromModel is the
//            model pose (rotation + translation, usually about the volume centre) that the mouse or
//            the left hand drives; identity by default.
//   image  - pixels, x to the right, y down, (0,0) the top-left corner; pixel (x,y) has its
//            centre at (x+0.5, y+0.5).
#include <cstdint>

#include "core/hd.hpp"
#include "core/math.hpp"
#include "transfer/trapezoid.hpp"

namespace ll::render {

enum class Projection : int { Perspective = 0, Orthographic = 1 };

// A pinhole or orthographic camera in world (RAS+ mm). forward/up/right are orthonormal
// (right = forward x up): image x grows along `right`, image y grows along `-up`.
struct Camera {
  Projection projection = Projection::Perspective;
  Vec3f position{0.f, 0.f, 0.f};  // eye (perspective) or centre of the image plane (ortho)
  Vec3f forward{0.f, 0.f, -1.f};
  Vec3f up{0.f, 1.f, 0.f};
  Vec3f right{1.f, 0.f, 0.f};
  float tanHalfFovY = 0.26794919f;  // tan(15 deg): VTK's default 30 deg view angle
  float orthoHalfHeight = 100.f;    // mm, half of the visible height (orthographic)
  int width = 512, height = 512;    // full-resolution image size in pixels
};

// Phong coefficients; the defaults are VTK's (vtkVolumeProperty / the VTK harness).
struct PhongParams {
  float ambient = 0.2f, diffuse = 0.7f, specular = 0.3f, power = 10.f;
};

enum class GradientMode : int {
  Precomputed = 0,  // central differences per voxel once (int16 x 4), trilinear per sample
  OnTheFly = 1,     // central differences of the trilinear field per sample (6 more samples)
};

// A clip plane in the volume's own world frame (RAS+ mm, before the model pose, so it turns with
// the head): points with dot(normal, p) >= offset are kept, the other side is cut away. Up to
// kMaxClipPlanes at once; all of them apply (the kept region is the intersection).
struct ClipPlane {
  Vec3f normal{1.f, 0.f, 0.f};
  float offset = 0.f;
};
inline constexpr int kMaxClipPlanes = 3;
struct ClipPlanes {
  ClipPlane planes[kMaxClipPlanes];
  int count = 0;
};

struct RenderSettings {
  float stepVoxels = 0.5f;          // sample distance, in voxels of the smallest spacing
  float opacityUnitVoxels = 0.f;    // 0: the TF's own (default 1 voxel of the smallest spacing)
  bool shading = true;              // Phong with a headlight
  PhongParams phong;
  // Gradient-magnitude weighting: lighting is blended in with w = min(1, |g| / gRef) where
  // gRef = gradientRefFraction * (TF value range) per mm, so flat, noisy regions are not lit.
  // 0 disables the weighting (always fully lit, as VTK).
  float gradientRefFraction = 0.01f;
  float earlyTermination = 0.99f;   // stop a ray once its accumulated opacity reaches this
  bool jitter = true;               // deterministic per-pixel start offset in [0, step)
  bool emptySpaceSkipping = true;
  // Pre-integrated classification (Engel et al. 2001) for the plain TF: each step is classified
  // from its front and back values, so a large step keeps thin layers. The lens and the
  // label-aware sampling of layered MRI stay post-classified (1-D table per sample).
  bool preintegrated = false;
  Rgbaf background{0.f, 0.f, 0.f, 1.f};  // composited behind the volume (alpha 0: transparent)
  // Progressive rendering: render at 1/downsample of the camera's resolution (the result is
  // upscaled to the full size) and with stepVoxels * stepScale.
  int downsample = 1;
  float stepScale = 1.f;
  ClipPlanes clip;  // none by default
};

// A cheaper version of `s` for interaction (view moving): half resolution, double step.
inline RenderSettings coarseSettings(const RenderSettings& s, int downsample = 2, float stepScale = 2.f) {
  RenderSettings c = s;
  c.downsample = downsample;
  c.stepScale = stepScale;
  return c;
}

// What a classifier may know about the ray it classifies for (the lens tests its screen-space
// window with px/py and its cone with the world ray).
struct RayContext {
  float px = 0.f, py = 0.f;  // pixel centre in FULL-resolution image pixels (also when coarse)
  Vec3f originWorld, dirWorld;  // world mm; dirWorld is unit length
  Vec3f originVoxel, dirVoxel;  // voxel space: p(t) = originVoxel + t * dirVoxel
  float tEnter = 0.f, tExit = 0.f;  // the ray's span inside the volume box, mm along dirWorld
};

// Per-frame statistics. Samples are counted where the ray marched (samples) and where empty
// space skipping jumped over them (skipped: what a march without skipping would have taken).
struct FrameStats {
  double ms = 0.0;
  std::uint64_t rays = 0, samples = 0, skipped = 0, shaded = 0;
  std::uint64_t packetRays = 0;  // of rays: those marched in SIMD ray packets (the CPU's fast path)
  int width = 0, height = 0;  // resolution actually rendered
  bool cancelled = false;
  double skippedShare() const {
    double all = double(samples) + double(skipped);
    return all > 0.0 ? double(skipped) / all : 0.0;
  }
};

}  // namespace ll::render
