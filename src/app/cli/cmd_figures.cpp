// `layerlens figures --ct CT --mri LAYERED_OR_T1 -o DIR`: the paper's Fig. 6 and Fig. 7 on real
// scans (issue 5, docs/lens.md).
//   Fig. 6 (CT, preset ct-head): the lens shows (a) bone, (b) muscle, (c) skin; (d) the full head.
//   Fig. 7 (MRI, preset mri-layers): the lens shows (a) CSF, (b) GM, (c) WM; (d) all three.
// Plus the sampling comparison (a GM-only cut through the layered MRI, plain trilinear vs
// label-aware: the false GM shell), one contact sheet (figures.png) and an HTML page (index.html).
//
// The MRI input is a layered volume (a `layerlens mri` output folder with layers.nii.gz, a layers
// file, or any volume whose values lie in the 12-bit bands), or a T1: then the MRI pipeline
// (ll::mri) makes the layered volume first; if that fails the T1 is shown with mri-t1 and the page
// says so. --labels SEG band-remaps --mri's intensities by an existing label map (FAST: 1 CSF,
// 2 GM, 3 WM) instead of segmenting.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/cli/cli_lens_options.hpp"
#include "app/cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/png.hpp"
#include "io/volume_io.hpp"
#include "lens/lens_tf.hpp"
#include "mri/bands.hpp"
#include "mri/grid.hpp"
#include "mri/pipeline.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "transfer/tf_io.hpp"

namespace ll::cli {

namespace fs = std::filesystem;

namespace {

struct FiguresArgs {
  std::string ct, mri, labels, out;
  int size = 512;
  std::string ctView = "anterior", mriView = "left";
  double ctElevation = 10, mriElevation = 20, ctAzimuth = -25, mriAzimuth = -20;
  std::string lensFrac = "0.5,0.42,0.22";
  bool noOutline = false;
};

struct Figure {
  std::string file, caption;
};

struct MriInput {
  std::shared_ptr<const Volume> volume;
  TransferFunction tf;
  bool layered = false;
  std::string how;  // one line for the page
};

void say(const Context& ctx, const std::string& s) {
  ctx.sinks().info(s);  // "layerlens figures: ...", above the progress bar
}

render::NamedView viewOf(const std::string& s, const char* field) {
  using render::NamedView;
  if (s == "anterior") return NamedView::Anterior;
  if (s == "posterior") return NamedView::Posterior;
  if (s == "left") return NamedView::Left;
  if (s == "right") return NamedView::Right;
  if (s == "superior") return NamedView::Superior;
  if (s == "inferior") return NamedView::Inferior;
  throw InputError("", field, "expected anterior|posterior|left|right|superior|inferior, got '" + s + "'");
}

// Values only in {0} and the 12-bit bands, at least two bands used: a layered volume.
bool looksLayered(const Volume& v, const mri::BandSet& bands) {
  ValueRange r = v.valueRange();
  if (r.min < 0 || r.max > 4095 || v.type() == VoxelType::Float32) return false;
  std::vector<std::int64_t> perBand(bands.bands.size(), 0);
  std::int64_t outside = 0, nonzero = 0;
  for (std::int64_t i = 0; i < v.voxelCount(); ++i) {
    double x = v.valueAt(i);
    if (x == 0) continue;
    ++nonzero;
    bool in = false;
    for (std::size_t b = 0; b < bands.bands.size(); ++b)
      if (x >= bands.bands[b].lo && x <= bands.bands[b].hi) {
        ++perBand[b];
        in = true;
        break;
      }
    outside += !in;
  }
  int used = int(std::count_if(perBand.begin(), perBand.end(), [](std::int64_t n) { return n > 0; }));
  return nonzero > 0 && outside == 0 && used >= 2;
}

// Labels on the intensity's grid: nearest label voxel at the same world position (the FAST
// labels and FSL's brain are stored with different axis orders).
mri::MaskGrid labelsOnGrid(const Volume& labels, const Volume& like) {
  mri::MaskGrid g(like.dims(), like.spacing(), 0);
  Mat4 labelFromWorld = labels.voxelFromWorld();
  Mat4 m = labelFromWorld * like.worldFromVoxel();
  const Dims d = like.dims(), ld = labels.dims();
  for (std::int64_t k = 0; k < d.z; ++k)
    for (std::int64_t j = 0; j < d.y; ++j)
      for (std::int64_t i = 0; i < d.x; ++i) {
        Vec3 p = m.transformPoint(Vec3{double(i), double(j), double(k)});
        long a = std::lround(p.x), b = std::lround(p.y), c = std::lround(p.z);
        if (a < 0 || b < 0 || c < 0 || a >= ld.x || b >= ld.y || c >= ld.z) continue;
        double l = labels.valueAt(a, b, c);
        g(i, j, k) = std::uint8_t(l >= 1 && l <= 3 ? l : 0);
      }
  return g;
}

std::shared_ptr<const Volume> layeredVolume(const mri::LayeredVolume& lv, const Volume& like) {
  return std::make_shared<const Volume>(mri::toVolume(lv.layers, like, VoxelType::UInt16));
}

MriInput loadMri(const FiguresArgs& a, const Context& ctx) {
  MriInput m;
  fs::path p(a.mri);
  if (fs::is_directory(p)) {
    if (!fs::exists(p / "layers.nii.gz"))
      throw InputError(a.mri, "--mri", "expected a `layerlens mri` output folder with layers.nii.gz");
    p = p / "layers.nii.gz";
  }
  Volume v = io::readVolume(p);
  mri::BandSet bands;
  m.tf = loadTransferFunction("mri-layers");
  if (!a.labels.empty()) {
    Volume lab = io::readVolume(a.labels);
    mri::FloatGrid img = mri::toFloatGrid(v);
    mri::MaskGrid labels = labelsOnGrid(lab, v);
    mri::LayeredVolume lv = mri::remapBands(img, labels, bands);
    m.volume = layeredVolume(lv, v);
    m.layered = true;
    m.how = "layered volume: the intensities of " + p.filename().string() + " band-remapped by the labels of " +
            fs::path(a.labels).filename().string() + " (no segmentation run)";
    return m;
  }
  if (looksLayered(v, bands)) {
    m.volume = std::make_shared<const Volume>(std::move(v));
    m.layered = true;
    m.how = "layered volume " + p.filename().string();
    return m;
  }
  say(ctx, "the MRI is not layered: running the MRI pipeline (brain extraction, bias, segmentation, bands)");
  try {
    auto t0 = std::chrono::steady_clock::now();
    mri::PipelineOptions po;
    po.threads = ctx.threads;
    const Sinks sinks = ctx.sinks();
    mri::PipelineResult r = mri::runPipeline(mri::toFloatGrid(v), v.worldFromVoxel(), po, sinks);
    m.volume = layeredVolume(r.layered, v);
    m.layered = true;
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f s", s);
    m.how = "T1 " + p.filename().string() + " layered by the MRI pipeline (" + buf + ")";
  } catch (const std::exception& e) {
    std::fprintf(stderr, "figures: WARNING: the MRI pipeline failed (%s); showing the T1 with mri-t1 instead\n", e.what());
    m.volume = std::make_shared<const Volume>(std::move(v));
    m.tf = resolveUnits(loadTransferFunction("mri-t1"), *m.volume);
    m.layered = false;
    m.how = std::string("WARNING: the MRI pipeline failed (") + e.what() + "); the raw T1 is shown with mri-t1, " +
            "so Fig. 7 shows its bands, not CSF/GM/WM";
  }
  return m;
}

// A thin dark ring just outside each lens window (the image is the render; only the ring is
// drawn over it), so the lens is visible in a still picture.
void drawOutline(Image& img, const LensSet& s) {
  for (int l = 0; l < s.count; ++l) {
    const Lens& L = s.lenses[l];
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) {
        float d = lensSignedDistance(L, float(x) + 0.5f, float(y) + 0.5f);
        if (d >= 0.5f && d < 2.5f) img.at(x, y) = Rgba8{250, 210, 60, 255};
      }
  }
}

struct Scene {
  render::CpuRenderer* renderer;
  render::ViewSpec view;
  render::RenderSettings settings;
};

Image renderScene(const Scene& s, const LensSet& lenses, bool outline) {
  s.renderer->setLenses(lenses);
  render::Camera cam = render::makeViewCamera(s.view, s.renderer->geometry());
  Image img;
  s.renderer->render(cam, s.settings, img);
  if (outline) drawOutline(img, lenses);
  return img;
}

// Renders one picture, writes it and files it under its caption and its row of the contact sheet.
struct Album {
  const Context& ctx;
  fs::path out;
  std::vector<Figure> figs;
  std::vector<std::vector<Image>> rows;

  void shoot(const Scene& sc, const LensSet& lenses, bool outline, const std::string& file,
             const std::string& caption, std::vector<Image>& row) {
    Image img = renderScene(sc, lenses, outline);
    io::writePng(img, out / file);
    figs.push_back({file, caption});
    ctx.sinks().report("figures", std::min(1.0, double(figs.size()) / 10.0));  // 10 pictures (8 without a layered MRI)
    row.push_back(std::move(img));
    say(ctx, "wrote " + file);
  }
};

void writeSheet(const std::vector<std::vector<Image>>& rows, const fs::path& path) {
  int w = 0, h = 0, gap = 8, cols = 0;
  for (const auto& r : rows) {
    cols = std::max(cols, int(r.size()));
    for (const auto& i : r) {
      w = std::max(w, i.width());
      h = std::max(h, i.height());
    }
  }
  Image sheet(cols * w + (cols + 1) * gap, int(rows.size()) * h + (int(rows.size()) + 1) * gap, Rgba8{255, 255, 255, 255});
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      const Image& i = rows[r][c];
      int ox = gap + int(c) * (w + gap), oy = gap + int(r) * (h + gap);
      for (int y = 0; y < i.height(); ++y)
        for (int x = 0; x < i.width(); ++x) sheet.at(ox + x, oy + y) = i.at(x, y);
    }
  io::writePng(sheet, path);
}

int runFigures(const FiguresArgs& a, const Context& ctx) {
  if (a.size < 64 || a.size > 4096) throw InputError("", "--size", "expected 64..4096 pixels");
  std::vector<double> lf;
  {
    std::stringstream ss(a.lensFrac);
    std::string item;
    while (std::getline(ss, item, ',')) lf.push_back(std::atof(item.c_str()));
    if (lf.size() != 3 || !(lf[2] > 0 && lf[2] < 1))
      throw InputError("", "--lens-at", "expected X,Y,R as fractions of the image size, got '" + a.lensFrac + "'");
  }
  // Every input is checked before the first figure is written, so a wrong path does not leave
  // half a page behind.
  for (auto [path, field] : {std::pair{&a.ct, "--ct"}, std::pair{&a.mri, "--mri"}, std::pair{&a.labels, "--labels"}})
    if (!path->empty() && !fs::exists(*path)) throw InputError(*path, field, "no such file or folder");
  fs::path out(a.out);
  fs::create_directories(out);
  const int S = a.size;
  Lens base;
  base.cx = float(lf[0] * S);
  base.cy = float(lf[1] * S);
  base.radius = float(lf[2] * S);
  base.soft = 0.02f * float(S);
  const bool outline = !a.noOutline;
  Album album{ctx, out, {}, {}};
  render::CpuRendererOptions ro;
  ro.threads = ctx.threads;

  // ---- Fig. 6: CT
  {
    say(ctx, "reading " + a.ct);
    auto vol = std::make_shared<const Volume>(io::readVolume(a.ct));
    TransferFunction tf = resolveUnits(loadTransferFunction("ct-head"), *vol);
    render::CpuRenderer r(vol, ro);
    r.setProgress(ctx.sinks().progress);
    r.setTransferFunction(tf);
    Scene sc{&r, {}, {}};
    sc.view.view = viewOf(a.ctView, "--ct-view");
    sc.view.azimuthDeg = a.ctAzimuth;
    sc.view.elevationDeg = a.ctElevation;
    sc.view.width = sc.view.height = S;
    std::vector<Image> row;
    const char* letters = "abc";
    const char* names[] = {"bone", "muscle", "skin"};
    for (int i = 0; i < 3; ++i) {
      Lens l = base;
      l.band = findBand(tf, names[i]);
      if (l.band < 0) throw InputError("ct-head", "bands", std::string("expected a band named ") + names[i]);
      // The faint bands get more opacity inside the lens, so the layer reads as a surface.
      l.boost = i == 2 ? 4.f : (i == 1 ? 1.5f : 1.f);
      LensSet s;
      s.add(l);
      album.shoot(sc, s, outline, std::string("fig6_") + letters[i] + "_" + names[i] + ".png",
                  std::string("Fig. 6(") + letters[i] + "): CT, the lens shows " + names[i] + " only", row);
    }
    album.shoot(sc, {}, false, "fig6_d_full.png", "Fig. 6(d): CT, the full head (ct-head: skin, muscle, bone)", row);
    album.rows.push_back(std::move(row));
  }

  // ---- Fig. 7: MRI
  std::string mriHow;
  {
    say(ctx, "reading " + a.mri);
    MriInput m = loadMri(a, ctx);
    mriHow = m.how;
    say(ctx, m.how);
    render::CpuRenderer r(m.volume, ro);
    r.setProgress(ctx.sinks().progress);
    r.setTransferFunction(m.tf);
    if (m.layered) r.setLabelBands(labelBandsFor("labels", m.tf));
    Scene sc{&r, {}, {}};
    sc.view.view = viewOf(a.mriView, "--mri-view");
    sc.view.azimuthDeg = a.mriAzimuth;
    sc.view.elevationDeg = a.mriElevation;
    sc.view.width = sc.view.height = S;
    std::vector<Image> row;
    const char* letters = "abc";
    const char* captions[] = {"CSF", "grey matter", "white matter"};
    const int nb = std::min<int>(3, int(m.tf.bands.size()));
    for (int i = 0; i < nb; ++i) {
      Lens l = base;
      l.band = i;
      l.boost = i == 0 ? 3.f : 1.f;
      LensSet s;
      s.add(l);
      const std::string& band = m.tf.bands[std::size_t(i)].name;
      album.shoot(sc, s, outline, std::string("fig7_") + letters[i] + "_" + band + ".png",
                  std::string("Fig. 7(") + letters[i] + "): MRI, the lens shows " + (m.layered ? captions[i] : band.c_str()) +
                      " only",
                  row);
    }
    album.shoot(sc, {}, false, "fig7_d_all.png",
                m.layered ? "Fig. 7(d): MRI, all three tissues (mri-layers)" : "Fig. 7(d): the T1 (mri-t1)", row);
    album.rows.push_back(std::move(row));

    // Sampling comparison: only GM, inside a slab through the middle of the brain (context
    // faded out), so the slab's cut face shows the tissue pattern; trilinear vs label-aware.
    if (m.layered) {
      Vec3 centre;
      double rad;
      render::volumeSphere(r.geometry(), centre, rad);
      render::ViewSpec v = sc.view;
      v.view = render::NamedView::Superior;
      v.azimuthDeg = 0;
      v.elevationDeg = 0;
      render::Camera cam = render::makeViewCamera(v, r.geometry());
      double focal = dot(Vec3f(centre) - cam.position, cam.forward);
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
        r.setLabelBands(labels ? labelBandsFor("labels", m.tf) : render::LabelBandsView{});
        album.shoot(cut, s, false, labels ? "sampling_labels_gm.png" : "sampling_trilinear_gm.png",
                    labels ? "Label-aware sampling, GM only, cut 12 mm above the centre: no false GM"
                           : "Plain trilinear sampling, GM only, same cut: a false GM shell lines every CSF|WM and WM|background border",
                    cmp);
      }
      album.rows.push_back(std::move(cmp));
    }
  }

  writeSheet(album.rows, out / "figures.png");
  std::ostringstream html;
  html << "<!doctype html><html><head><meta charset=\"utf-8\"><title>LayerLens figures</title>"
          "<style>body{font-family:sans-serif;background:#222;color:#eee}figure{display:inline-block;margin:8px}"
          "img{width:320px}figcaption{width:320px;font-size:13px}</style></head><body>"
       << "<h1>LayerLens: the paper's Fig. 6 and Fig. 7 on real scans</h1>"
       << "<p>CT: " << a.ct << "<br>MRI: " << a.mri << " &mdash; " << mriHow << "</p>";
  for (const auto& f : album.figs)
    html << "<figure><a href=\"" << f.file << "\"><img src=\"" << f.file << "\"></a><figcaption>" << f.caption
         << "</figcaption></figure>\n";
  html << "<p>Contact sheet: <a href=\"figures.png\">figures.png</a></p></body></html>\n";
  const std::string page = html.str();
  writeAtomically(out / "index.html", [&](const fs::path& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f << page;
    if (!f) throw InputError(tmp.string(), "index.html", "could not write the page");
  });
  ctx.sinks().report("figures", 1.0);
  say(ctx, "wrote " + (out / "figures.png").string() + " and " + (out / "index.html").string());
  return 0;
}

}  // namespace

void addFiguresCommand(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<FiguresArgs>();
  auto* sub = app.add_subcommand("figures", "The paper's Fig. 6 (CT) and Fig. 7 (MRI) lens figures, PNGs + contact sheet");
  sub->add_option("--ct", a->ct, "Head CT (HU)")->required();
  sub->add_option("--mri", a->mri, "Layered MRI (layerlens mri folder, layers file) or a T1")->required();
  sub->add_option("--labels", a->labels, "Label map for --mri (1 CSF, 2 GM, 3 WM): band-remap instead of segmenting");
  sub->add_option("-o,--output", a->out, "Output folder")->required();
  sub->add_option("--size", a->size, "Image size in pixels (square)")->capture_default_str();
  sub->add_option("--ct-view", a->ctView, "View of the CT")->capture_default_str();
  sub->add_option("--mri-view", a->mriView, "View of the MRI")->capture_default_str();
  sub->add_option("--ct-azimuth", a->ctAzimuth, "Degrees")->capture_default_str();
  sub->add_option("--mri-azimuth", a->mriAzimuth, "Degrees")->capture_default_str();
  sub->add_option("--ct-elevation", a->ctElevation, "Degrees")->capture_default_str();
  sub->add_option("--mri-elevation", a->mriElevation, "Degrees")->capture_default_str();
  sub->add_option("--lens-at", a->lensFrac, "Lens X,Y,R as fractions of the image size")->capture_default_str();
  sub->add_flag("--no-outline", a->noOutline, "Do not draw the lens outline");
  sub->callback([a, &ctx] { ctx.run = [a, &ctx] { return runFigures(*a, ctx); }; });
}

}  // namespace ll::cli
