#include "report/figures.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/memory_budget.hpp"
#include "io/png.hpp"
#include "lens/lens_outline.hpp"
#include "lens/lens_tf.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "report/contact_sheet.hpp"

namespace ll::report {

namespace fs = std::filesystem;

namespace {

struct Scene {
  render::Renderer* renderer;
  render::ViewSpec view;
  render::RenderSettings settings;
};

// Renders one picture, writes it and files it under its caption and its row of the contact sheet.
struct Album {
  fs::path out;
  const Sinks& sinks;
  std::vector<PageFigure> figs;
  std::vector<std::vector<Image>> rows;

  void shoot(const Scene& sc, const LensSet& lenses, bool outline, const std::string& file,
             const std::string& caption, std::vector<Image>& row) {
    sc.renderer->setLenses(lenses);
    const render::Camera cam = render::makeViewCamera(sc.view, sc.renderer->geometry());
    Image img;
    sc.renderer->render(cam, sc.settings, img);
    if (outline) drawLensOutline(img, lenses);
    io::writePng(img, out / file);
    figs.push_back({file, caption});
    row.push_back(std::move(img));
    sinks.info("wrote " + file);
    sinks.report("figures", std::min(1.0, double(figs.size()) / 10.0));  // 10 pictures (8 without a layered MRI)
  }
};

render::ViewSpec sized(render::ViewSpec v, int size) {
  v.width = v.height = size;
  return v;
}

// The pictures writeFigures keeps until the contact sheet is written, and the sheet: rows of
// up to 4 square cells of `size` (Fig. 6, Fig. 7, the sampling comparison of a layered MRI).
std::uint64_t pictureBytes(int size, bool layered) {
  const SheetStyle st;
  const std::uint64_t s = std::uint64_t(size), rows = layered ? 3 : 2, cells = layered ? 10 : 8;
  const std::uint64_t sheet = (4 * s + 5 * std::uint64_t(st.gap)) * (rows * s + (rows + 1) * std::uint64_t(st.gap));
  return (cells * s * s + sheet) * sizeof(Rgba8);
}

}  // namespace

FiguresResult writeFigures(const FigureScan& ct, const LayeredScan& mri, const FiguresOptions& o,
                           const fs::path& outDir, const Sinks& sinks) {
  LL_CHECK(ct.volume && mri.volume);
  LL_CHECK(o.size > 0 && o.lensR > 0);
  const int S = o.size;
  Lens base;
  base.cx = float(o.lensX * S);
  base.cy = float(o.lensY * S);
  base.radius = float(o.lensR * S);
  base.soft = 0.02f * float(S);
  // The cap covers what is held at once: both scans, the pictures, and the renderer at work with
  // its own data. Both renderers are made (their memory plans checked) before the first picture
  // is written, so a refusal leaves nothing behind; the CT's is released before the MRI's first
  // frame builds its gradients, so each plan gets the cap less the other scan and the pictures.
  const std::uint64_t pictures = pictureBytes(S, mri.layered);
  const std::uint64_t ctBytes = ct.volume->byteSize(), mriBytes = mri.volume->byteSize();
  const bool capped = o.memoryCap > 0;
  if (capped)
    checkMemoryCap({{{"CT volume", ctBytes}, {"MRI volume", mriBytes}, {"pictures", pictures}}}, o.memoryCap,
                   "the figures");
  // (At least 1 byte: a renderer's cap of 0 would mean its default budget.)
  auto capLess = [&](std::uint64_t held) -> std::uint64_t {
    return !capped ? 0 : o.memoryCap > held ? o.memoryCap - held : 1;
  };
  render::CpuRendererOptions ro;
  ro.threads = o.threads;
  ro.memoryCap = capLess(ctBytes + pictures);
  std::unique_ptr<render::Renderer> mriRenderer = std::make_unique<render::CpuRenderer>(mri.volume, ro);
  // The MRI renderer's skipping grids stay while the CT renders.
  ro.memoryCap = capLess(std::uint64_t(mriRenderer->memoryBytes()) + pictures);
  std::unique_ptr<render::Renderer> ctRenderer = std::make_unique<render::CpuRenderer>(ct.volume, ro);
  fs::create_directories(outDir);
  Album album{outDir, sinks, {}, {}};

  // ---- Fig. 6: CT
  {
    render::Renderer& r = *ctRenderer;
    r.setTransferFunction(ct.tf);
    Scene sc{&r, sized(o.ctView, S), {}};
    std::vector<Image> row;
    const char* letters = "abc";
    const char* names[] = {"bone", "muscle", "skin"};
    for (int i = 0; i < 3; ++i) {
      Lens l = base;
      l.band = findBand(ct.tf, names[i]);
      if (l.band < 0) throw InputError(ct.tf.name, "bands", std::string("expected a band named ") + names[i]);
      // The faint bands get more opacity inside the lens, so the layer reads as a surface.
      l.boost = i == 2 ? 4.f : (i == 1 ? 1.5f : 1.f);
      LensSet s;
      s.add(l);
      album.shoot(sc, s, o.outline, std::string("fig6_") + letters[i] + "_" + names[i] + ".png",
                  std::string("Fig. 6(") + letters[i] + "): CT, the lens shows " + names[i] + " only", row);
    }
    album.shoot(sc, {}, false, "fig6_d_full.png",
                "Fig. 6(d): CT, the full head (ct-head: skin, muscle, bone)", row);
    album.rows.push_back(std::move(row));
  }
  ctRenderer.reset();

  // ---- Fig. 7: MRI
  {
    render::Renderer& r = *mriRenderer;
    r.setTransferFunction(mri.tf);
    if (mri.layered) r.setLabelBands(mri.labelBands);
    Scene sc{&r, sized(o.mriView, S), {}};
    std::vector<Image> row;
    const char* letters = "abc";
    const char* captions[] = {"CSF", "grey matter", "white matter"};
    const int nb = std::min<int>(3, int(mri.tf.bands.size()));
    for (int i = 0; i < nb; ++i) {
      Lens l = base;
      l.band = i;
      l.boost = i == 0 ? 3.f : 1.f;
      LensSet s;
      s.add(l);
      const std::string& band = mri.tf.bands[std::size_t(i)].name;
      album.shoot(sc, s, o.outline, std::string("fig7_") + letters[i] + "_" + band + ".png",
                  std::string("Fig. 7(") + letters[i] + "): MRI, the lens shows " +
                      (mri.layered ? captions[i] : band.c_str()) + " only",
                  row);
    }
    album.shoot(sc, {}, false, "fig7_d_all.png",
                mri.layered ? "Fig. 7(d): MRI, all three tissues (mri-layers)" : "Fig. 7(d): the T1 (mri-t1)",
                row);
    album.rows.push_back(std::move(row));

    // Sampling comparison: only GM, inside a slab through the middle of the brain (context
    // faded out), so the slab's cut face shows the tissue pattern; trilinear vs label-aware.
    if (mri.layered) {
      Vec3 centre;
      double rad;
      render::volumeSphere(r.geometry(), centre, rad);
      render::ViewSpec v = sc.view;
      v.view = render::NamedView::Superior;
      v.azimuthDeg = 0;
      v.elevationDeg = 0;
      const render::Camera cam = render::makeViewCamera(v, r.geometry());
      const double focal = dot(Vec3f(centre) - cam.position, cam.forward);
      LensSet s;
      s.contextFade = 0.f;
      Lens l;
      l.cx = l.cy = 0.5f * float(S);
      l.radius = 2.f * float(S);
      l.band = 1;
      l.depthNear = float(focal - 12.0);
      l.depthFar = float(focal + 200.0);
      s.add(l);
      Scene cut{&r, v, sc.settings};
      std::vector<Image> cmp;
      for (int labels = 0; labels < 2; ++labels) {
        r.setLabelBands(labels ? mri.labelBands : render::LabelBandsView{});
        album.shoot(cut, s, false, labels ? "sampling_labels_gm.png" : "sampling_trilinear_gm.png",
                    labels ? "Label-aware sampling, GM only, cut 12 mm above the centre: no false GM"
                           : "Plain trilinear sampling, GM only, same cut: a false GM shell lines every "
                             "CSF|WM and WM|background border",
                    cmp);
      }
      album.rows.push_back(std::move(cmp));
    }
  }

  FiguresResult res;
  res.sheet = outDir / "figures.png";
  res.page = outDir / "index.html";
  io::writePng(contactSheet(album.rows), res.sheet);
  FigurePage page;
  page.title = "LayerLens figures";
  page.heading = "LayerLens: the paper's Fig. 6 and Fig. 7 on real scans";
  page.lines = {"CT: " + ct.source, "MRI: " + mri.source + " \u2014 " + mri.how};
  page.figures = album.figs;
  page.sheet = res.sheet.filename().string();
  writeFigurePage(page, res.page);
  res.figures = std::move(album.figs);
  sinks.info("wrote " + res.sheet.string() + " and " + res.page.string());
  sinks.report("figures", 1.0);
  return res;
}

}  // namespace ll::report
