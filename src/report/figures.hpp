#pragma once
// The paper's lens figures on real scans (issue 5, docs/lens.md), as `layerlens figures` writes
// them into a folder:
//   Fig. 6 (a CT with ct-head): the lens shows (a) bone, (b) muscle, (c) skin; (d) the full head.
//   Fig. 7 (a layered MRI with mri-layers): the lens shows (a) CSF, (b) GM, (c) WM; (d) all three.
// Plus the sampling comparison (a GM-only cut through the layered MRI, plain trilinear vs
// label-aware: the false GM shell), the contact sheet figures.png (one row per figure) and the
// page index.html. The inputs come ready (volumes and TFs); reading them is the caller's job.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "core/volume.hpp"
#include "mri/bands.hpp"
#include "render/kernel/camera_setup.hpp"
#include "render/kernel/labeled_sampler.hpp"
#include "report/figure_page.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::report {

struct FigureScan {
  std::shared_ptr<const Volume> volume;
  TransferFunction tf;  // in data units (resolveUnits applied)
  std::string source;   // what the page names as the input (a path)
};

struct LayeredScan : FigureScan {
  // A layered volume (bands csf, gm, wm as TF bands 0, 1, 2). false: a plain T1 shown with its
  // own TF, the page says so and the sampling comparison is left out.
  bool layered = false;
  std::string how;                    // one line for the page: where the layers came from
  render::LabelBandsView labelBands;  // label-aware sampling of the layered volume
};

struct FiguresOptions {
  int size = 512;  // square images, pixels
  // View of each scan (view, azimuth, elevation); width and height come from `size`.
  render::ViewSpec ctView{render::NamedView::Anterior, -25, 10};
  render::ViewSpec mriView{render::NamedView::Left, -20, 20};
  double lensX = 0.5, lensY = 0.42, lensR = 0.22;  // lens centre and radius, fractions of `size`
  bool outline = true;                             // draw the lens ring (lens_outline.hpp)
  int threads = 0;                                 // renderer threads (0: all cores)
  // --mem-cap-gib (bytes): both scans, the pictures and each renderer's own data (its memory
  // plan, render/cpu/cpu_renderer_memory.cpp) within it, checked before the first picture is
  // written. 0: none given; the renderers keep their default budget, as `layerlens render`'s do.
  std::uint64_t memoryCap = 0;
};

struct FiguresResult {
  std::vector<PageFigure> figures;    // every picture written, in order
  std::filesystem::path sheet, page;  // figures.png, index.html
};

// Renders and writes everything into outDir (created). Throws InputError when the CT's TF has no
// band named bone, muscle or skin, or when the scans, pictures and renderers need more than
// a memoryCap (naming the figure; nothing is written then). Each file is written atomically; sinks.info names each one.
FiguresResult writeFigures(const FigureScan& ct, const LayeredScan& mri, const FiguresOptions& options,
                           const std::filesystem::path& outDir, const Sinks& sinks = {});

}  // namespace ll::report
