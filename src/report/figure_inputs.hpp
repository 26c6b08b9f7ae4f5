#pragma once
// The two inputs of `layerlens figures`, read through the input resolver (ll::scene):
//   the CT (a file, a DICOM folder, an .inv3) with ct-head, whose bands Fig. 6 shows;
//   the MRI as a layered volume with its TF: a `layerlens mri` folder or layers.nii.gz with its
//   layers.json (bands from there), a volume whose values lie in the 12-bit bands, a volume
//   band-remapped by a label map (FAST: 1 CSF, 2 GM, 3 WM), or a T1 that the MRI pipeline
//   layers first; if the pipeline fails the T1 is shown with mri-t1 and `how` says so.
#include <cstdint>
#include <filesystem>

#include "core/progress.hpp"
#include "report/figures.hpp"

namespace ll::report {

// memoryCap: --mem-cap-gib in bytes (0: the default cap), for the reads and the MRI pipeline;
// what is over it is refused with an InputError naming the figure, before allocating.

// Throws ll::InputError for an unreadable input; warns (sinks) when the CT is not in HU.
FigureScan readFigureCt(const std::filesystem::path& ct, std::uint64_t memoryCap = 0, const Sinks& sinks = {});

// labels: empty, or a label map on any grid (resampled to the MRI's by world position).
// threads: the pipeline's worker threads (0: all cores). A T1 over the cap for the pipeline is
// refused, not shown unlayered.
LayeredScan readFigureMri(const std::filesystem::path& mri, const std::filesystem::path& labels, int threads,
                          std::uint64_t memoryCap = 0, const Sinks& sinks = {});

}  // namespace ll::report
