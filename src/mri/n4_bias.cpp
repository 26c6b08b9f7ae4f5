#include "mri/n4_bias.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include <itkBSplineControlPointImageFilter.h>
#include <itkEventObject.h>
#include <itkImage.h>
#include <itkN4BiasFieldCorrectionImageFilter.h>
#include <itkShrinkImageFilter.h>

#include "core/error.hpp"

namespace ll::mri {
namespace {

using FImage = itk::Image<float, 3>;
using MImage = itk::Image<unsigned char, 3>;

template <class I, class T>
typename I::Pointer toItk(const Grid<T>& g) {
  auto img = I::New();
  typename I::RegionType region;
  typename I::SizeType size;
  size[0] = itk::SizeValueType(g.dims.x);
  size[1] = itk::SizeValueType(g.dims.y);
  size[2] = itk::SizeValueType(g.dims.z);
  region.SetSize(size);
  img->SetRegions(region);
  typename I::SpacingType sp;
  for (unsigned a = 0; a < 3; ++a) sp[a] = g.spacing[int(a)];
  img->SetSpacing(sp);
  img->Allocate();
  std::memcpy(img->GetBufferPointer(), g.v.data(), g.v.size() * sizeof(T));
  return img;
}

}  // namespace

N4Result n4BiasCorrection(const FloatGrid& image, const MaskGrid& mask, const N4Options& o, const Sinks& sinks) {
  LL_CHECK(image.dims == mask.dims);
  sinks.report("bias field (N4)", 0.0);
  MaskGrid fitMask = mask;
  FloatGrid positive = image;
  std::int64_t used = 0;
  for (std::int64_t n = 0; n < image.size(); ++n) {
    if (!(image[n] > 0)) { fitMask[n] = 0; positive[n] = 0.f; }
    used += fitMask[n] != 0;
  }
  if (used < 1000) throw InputError("", "mask", "too few positive voxels in the mask for N4");
  auto itkImage = toItk<FImage>(positive);
  auto itkMask = toItk<MImage>(fitMask);
  const int work = o.threads > 0 ? o.threads : int(std::max(1u, std::thread::hardware_concurrency()));

  unsigned shrink[3];
  for (int a = 0; a < 3; ++a) shrink[a] = unsigned(std::max(1.0, std::round(o.shrinkToMm / image.spacing[a])));
  auto si = itk::ShrinkImageFilter<FImage, FImage>::New();
  si->SetInput(itkImage);
  si->SetShrinkFactors(shrink);
  si->SetNumberOfWorkUnits(unsigned(work));
  auto sm = itk::ShrinkImageFilter<MImage, MImage>::New();
  sm->SetInput(itkMask);
  sm->SetShrinkFactors(shrink);
  sm->SetNumberOfWorkUnits(unsigned(work));

  using N4 = itk::N4BiasFieldCorrectionImageFilter<FImage, MImage, FImage>;
  auto n4 = N4::New();
  n4->SetInput(si->GetOutput());
  n4->SetMaskImage(sm->GetOutput());
  n4->SetMaskLabel(1);
  N4::VariableSizeArrayType iters(unsigned(o.iterations.size()));
  for (unsigned l = 0; l < o.iterations.size(); ++l) iters[l] = o.iterations[l];
  n4->SetMaximumNumberOfIterations(iters);
  n4->SetNumberOfFittingLevels(unsigned(o.iterations.size()));
  n4->SetConvergenceThreshold(o.convergence);
  N4::ArrayType cps;
  for (unsigned a = 0; a < 3; ++a) {
    double extent = double(image.dims[int(a)]) * image.spacing[int(a)];
    cps[a] = unsigned(std::max(4.0, std::ceil(extent / o.initialMeshMm) + 3));  // + spline order
  }
  n4->SetNumberOfControlPoints(cps);
  n4->SetNumberOfWorkUnits(unsigned(work));
  // Progress: ITK signals each N4 iteration; the fit is the first 80 % of the stage, the levels
  // equal parts of it (a level that converges early jumps to the next).
  const std::vector<unsigned> maxIters(o.iterations.begin(), o.iterations.end());
  n4->AddObserver(itk::IterationEvent(), [&sinks, &maxIters, f = n4.GetPointer()](const itk::EventObject&) {
    const unsigned level = f->GetCurrentLevel();
    if (level >= maxIters.size() || maxIters[level] == 0) return;
    const double inLevel = std::min(1.0, double(f->GetElapsedIterations()) / double(maxIters[level]));
    sinks.report("bias field (N4)", 0.8 * (double(level) + inLevel) / double(maxIters.size()));
  });
  n4->Update();
  sinks.report("bias field (N4)", 0.8);

  // Evaluate the log-bias B-spline lattice on the full-resolution grid.
  using Lattice = N4::BiasFieldControlPointLatticeType;
  using Reconstructor = itk::BSplineControlPointImageFilter<Lattice, N4::ScalarImageType>;
  auto rec = Reconstructor::New();
  rec->SetInput(n4->GetLogBiasFieldControlPointLattice());
  rec->SetSplineOrder(n4->GetSplineOrder());
  rec->SetSize(itkImage->GetLargestPossibleRegion().GetSize());
  rec->SetOrigin(itkImage->GetOrigin());
  rec->SetSpacing(itkImage->GetSpacing());
  rec->SetDirection(itkImage->GetDirection());
  rec->SetNumberOfWorkUnits(unsigned(work));
  rec->Update();
  using VecImage = Reconstructor::OutputImageType;
  const VecImage* lb = rec->GetOutput();
  const auto* p = lb->GetBufferPointer();

  N4Result r;
  r.bias = FloatGrid::like(image);
  double s = 0;
  std::int64_t cnt = 0;
  for (std::int64_t n = 0; n < image.size(); ++n) {
    r.bias[n] = float(p[n][0]);
    if (fitMask[n]) { s += r.bias[n]; ++cnt; }
  }
  const float off = cnt ? float(s / double(cnt)) : 0.f;  // field normalised to geometric mean 1 in the mask
  r.corrected = FloatGrid::like(image);
  for (std::int64_t n = 0; n < image.size(); ++n) {
    r.bias[n] = std::exp(r.bias[n] - off);
    r.corrected[n] = image[n] / r.bias[n];
  }
  sinks.report("bias field (N4)", 1.0);
  return r;
}

}  // namespace ll::mri
