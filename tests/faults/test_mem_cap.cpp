// --mem-cap-gib (issue 19, item 5): every command that reads a volume refuses, before
// allocating, what would need more than the cap: the volume itself (the readers), the renderer's
// tables (render/cpu/cpu_renderer_memory.cpp; the viewer's two renderers together,
// app/viewer/core/viewer_renderers.cpp), the CUDA renderer's device buffers
// (render/cuda/cuda_memory.cpp, checked here without a GPU) and the MRI pipeline's buffers
// (mri/footprint.hpp), with exit 2 and the figure it would need.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/volume_io.hpp"
#include "mri/footprint.hpp"
#include "mri/grid.hpp"
#include "mri/pipeline.hpp"
#include "app/viewer/core/movie_recorder.hpp"
#include "app/viewer/core/scene.hpp"
#include "app/viewer/core/session.hpp"
#include "app/viewer/core/viewer_renderers.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "render/cuda/cuda_memory.hpp"
#include "shell_phantom.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"

using namespace ll;

namespace {

std::string gib(double bytes) {
  char s[32];
  std::snprintf(s, sizeof s, "%.6f", bytes / double(1ull << 30));
  return s;
}

const char* kMni = "groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain.nii.gz";

// A shell phantom (shell_phantom.hpp) written to `file`.
std::string shells(const std::filesystem::path& file, int n, std::vector<double> fractions, std::vector<int> values) {
  const Volume v = test::shellVolume(n, fractions, values);
  io::writeVolume(v, file);
  return file.string();
}

// A head CT in HU (air, skin, bone, brain) and a layered MRI (background, CSF, GM, WM in the
// 12-bit bands of `layerlens mri`), 48^3 each (221 KiB).
std::string ctPhantom(const std::filesystem::path& dir) {
  return shells(dir / "ct.nii.gz", 48, {0.95, 0.85, 0.75}, {-1000, 40, 1200, 35});
}
std::string layeredPhantom(const std::filesystem::path& dir) {
  return shells(dir / "layers.nii.gz", 48, {0.9, 0.8, 0.6}, {0, 1000, 2500, 3500});
}

// The bytes of the item `what` in an estimate (0 when absent).
std::uint64_t itemBytes(const MemoryEstimate& e, const std::string& what) {
  for (const auto& i : e.items)
    if (i.what == what) return i.bytes;
  return 0;
}

// The message of the InputError `f` throws ("" when it throws none), and its field.
template <class F>
std::string refusal(F&& f, std::string* field = nullptr) {
  try {
    f();
  } catch (const InputError& e) {
    if (field) *field = e.field();
    return e.what();
  }
  return {};
}

std::string bidsDataset(const std::filesystem::path& dir, const std::filesystem::path& t1) {
  std::filesystem::create_directories(dir / "bids/sub-01/anat");
  std::ofstream(dir / "bids/dataset_description.json") << R"({"Name": "cap", "BIDSVersion": "1.8.0"})";
  std::filesystem::create_symlink(t1, dir / "bids/sub-01/anat/sub-01_T1w.nii.gz");
  return (dir / "bids").string();
}

}  // namespace

TEST(MemCap, RendererRefusesBeforeBuildingItsTables) {
  auto v = std::make_shared<const Volume>(Volume({64, 64, 64}, VoxelType::Int16));
  render::CpuRendererOptions o;
  o.threads = 1;
  o.memoryCap = 1u << 20;  // the volume (512 KiB) fits, its skipping grids and tables do not
  try {
    render::CpuRenderer r(v, o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rendering needs "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("volume 524288 bytes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("memory cap of 1.0 MiB"), std::string::npos) << e.what();
  }
  // Room for the grids (~0.3 MiB) and the compact gradients (1 MiB), not the records (2 MiB):
  // the grid steps down to the compact one.
  const std::uint64_t records = render::gradientGridBytes(render::GradientStorage::Records, v->voxelCount());
  o.memoryCap = v->byteSize() + render::kRendererTableAllowance + records * 9 / 10;
  {
    render::CpuRenderer r(v, o);
    EXPECT_EQ(r.gradientStorage(), render::GradientStorage::Compact);
  }
  o.gradientStorage = render::GradientStorage::Records;  // forced: refused, naming the gradients
  try {
    render::CpuRenderer r(v, o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gradients 2.0 MiB"), std::string::npos) << e.what();
  }
}

TEST(MemCap, PipelineRefusesBeforeAllocating) {
  mri::PipelineOptions o;
  const Dims d{256, 256, 256};
  const MemoryEstimate e = mri::pipelineFootprint(d, o);
  // Three classes, N4: 12 + 13 + 65 (segmentation, the larger stage) + 25 bytes a voxel.
  EXPECT_EQ(e.total(), std::uint64_t(d.count()) * (12 + 13 + 65 + 25));
  o.memoryCap = e.total() - 1;
  mri::FloatGrid g(d, {1, 1, 1}, 0.f);
  try {
    mri::runPipeline(g, Mat4::identity(), o);
    FAIL() << "expected an InputError";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("the MRI pipeline needs 1.80 GiB"), std::string::npos) << err.what();
  }
}

// Each command, on one small scan: a cap below the volume refuses the read; one above the
// volume but below the command's own buffers refuses those.
TEST(MemCap, EveryCommandRefusesOverTheCapWithExit2AndTheFigure) {
  const auto path = test::dataPath(kMni);
  LL_REQUIRE_DATA(path);
  const Volume v = io::readVolume(path);
  const std::string in = path.string();
  const std::string tiny = gib(double(v.byteSize()) / 4);
  const std::string roomy = gib(double(v.byteSize()) * 1.5);
  const std::filesystem::path dir = test::scratchDir();
  const std::string out = (dir / "out").string();
  const std::string ct = ctPhantom(dir), bids = bidsDataset(dir, path);
  const std::string data = test::dataPath("").string();
  // A viewer session on the scan, for `render --session` (the viewer's renderer, outside the window).
  app::Session session;
  session.input = path;
  session.tf = app::loadScene(path, "").tf;
  session.bandVisible.assign(session.tf.bands.size(), 1);
  session.width = session.height = 64;
  const std::string sessionFile = (dir / "view.json").string();
  app::saveSession(session, sessionFile);
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"info " + in + " --mem-cap-gib " + tiny, "memory cap"},
      {"convert " + in + " -o " + out + ".nii.gz --mem-cap-gib " + tiny, "memory cap"},
      {"tf show --volume " + in + " --mem-cap-gib " + tiny, "memory cap"},
      {"render " + in + " -o " + out + ".png --mem-cap-gib " + tiny, "memory cap"},
      {"render " + in + " -o " + out + ".png --mem-cap-gib " + roomy, "rendering needs "},
      {"bench " + in + " --frames 1 --mem-cap-gib " + tiny, "memory cap"},
      {"bench " + in + " --frames 1 --mem-cap-gib " + roomy, "rendering needs "},
      // The GPU's buffers (6.5 MiB) or, without a GPU, the CPU's: over the cap either way.
      {"render " + in + " -o " + out + ".png --backend cuda --mem-cap-gib " + roomy, "), over the memory cap of "},
      {"render --session " + sessionFile + " -o " + out + ".png --mem-cap-gib " + roomy, "rendering needs "},
      {"mri " + in + " -o " + out + " --mem-cap-gib " + tiny, "memory cap"},
      {"mri " + in + " -o " + out + " --mem-cap-gib " + roomy, "the MRI pipeline needs "},
      {"figures --ct " + ct + " --mri " + in + " -o " + out + " --mem-cap-gib " + tiny, "memory cap"},
      // A T1 over the cap for the pipeline is refused, not shown unlayered.
      {"figures --ct " + ct + " --mri " + in + " -o " + out + " --mem-cap-gib " + roomy, "the MRI pipeline needs "},
      {"bids " + bids + " " + out + " participant --mem-cap-gib " + tiny, "memory cap"},
      {"bids " + bids + " " + out + " participant --mem-cap-gib " + roomy, "the MRI pipeline needs "},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = test::runCli(c.args);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(" needs "), std::string::npos) << "the figure it would need: " << r.out;
    EXPECT_FALSE(std::filesystem::exists(out + ".nii.gz") || std::filesystem::exists(out + ".png")) << "nothing written";
  }
}

// figures: both scans, the pictures and the renderers within the cap, checked before the first
// picture is written.
TEST(MemCap, FiguresRefuseBeforeTheFirstPicture) {
  const std::filesystem::path dir = test::scratchDir();
  const std::string ct = ctPhantom(dir), mri = layeredPhantom(dir);
  const double volumes = 2.0 * 48 * 48 * 48 * 2;
  const std::string out = (dir / "figs").string();
  auto run = [&](double capBytes, const std::string& size) {
    return test::runCli("figures --ct " + ct + " --mri " + mri + " -o " + out + " --size " + size +
                        " --mem-cap-gib " + gib(capBytes));
  };
  // 512 x 512: ten pictures and the contact sheet (2088 x 1568) are 22.5 MiB.
  auto r = run(volumes + (1 << 20), "512");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("the figures needs 22.9 MiB (CT volume 221184 bytes + MRI volume 221184 bytes + pictures "
                       "22.5 MiB), over the memory cap of 1.4 MiB"),
            std::string::npos)
      << r.out;
  // Room for the pictures, not for a renderer's tables (16 MiB).
  r = run(volumes + 30.0 * (1 << 20), "512");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("rendering needs "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tables 16.0 MiB"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out)) << "nothing written";
  // Within the cap: every picture (64 x 64), the sheet and the page.
  r = run(volumes + 64.0 * (1 << 20), "64");
  EXPECT_EQ(r.code, 0) << r.out;
  int pngs = 0;
  for (const auto& e : std::filesystem::directory_iterator(out)) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 11);
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(out) / "index.html"));
}

// eval: each case's volumes and its pipeline run within the cap (the shared reference scans).
TEST(MemCap, EvalRefusesACaseOverTheCap) {
  const auto head = test::dataPath("groundtruth/skullstrip/mni152_t1_2mm_head.nii.gz");
  const auto colin = test::dataPath("mri/colin27_ch2_t1_1mm_head_with_skull.nii.gz");
  LL_REQUIRE_DATA(head);
  LL_REQUIRE_DATA(colin);
  const std::string data = test::dataPath("").string();
  const std::string out = (test::scratchDir() / "eval").string();
  const std::uint64_t headBytes = io::readVolume(head).byteSize(), colinBytes = io::readVolume(colin).byteSize();
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"eval skullstrip --mem-cap-gib " + gib(double(headBytes) / 2), "memory cap"},
      {"eval skullstrip --mem-cap-gib " + gib(double(headBytes) * 1.5),
       "brain extraction (bounded by the MRI pipeline's footprint) needs "},
      {"eval speed --mem-cap-gib " + gib(double(colinBytes) * 1.5), "the MRI pipeline needs "},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = test::runCli(c.args + " --data " + data + " -o " + out);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(" needs "), std::string::npos) << "the figure it would need: " << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(out)) << "no QC picture";
}

// The CUDA renderer's device buffers, computed on the host: the same bytes as the CPU plan's for
// the buffers both hold (the volume as stored, the int16 x 4 gradient records), and the rest
// from the sizes cuda_renderer.cu allocates.
TEST(MemCap, CudaPlanCountsTheDeviceBuffers) {
  const Volume v({64, 64, 64}, VoxelType::Int16);
  const std::int64_t n = v.voxelCount();
  render::CudaRendererOptions o;
  o.gradients = render::GradientMode::Precomputed;
  MemoryEstimate e = render::cudaMemoryEstimate(v.dims(), v.type(), o);
  EXPECT_EQ(itemBytes(e, "volume"), v.byteSize());
  EXPECT_EQ(itemBytes(e, "gradients"), render::gradientGridBytes(render::GradientStorage::Records, n));
  EXPECT_EQ(itemBytes(e, "volume texture"), 0u);
  // 8-voxel bricks over 63 cell edges: 8^3 bricks; a range (8 bytes), the context's flag and one
  // flag for each of 4 lenses and the faded context.
  EXPECT_EQ(itemBytes(e, "skipping bricks"), 512u * (8 + 1 + 5));
  // 9 tables (4 cached exponents, 4 lenses, the faded context) of 16384 RGBA floats and their
  // 16385 prefixes, the baked table's prefix and the counters.
  EXPECT_EQ(itemBytes(e, "tables"), 9u * (16384 * 16 + 16385 * 4) + 16385 * 4 + 24);
  // Texture storage: a second copy of the volume and of the gradients in 3D arrays.
  o.storage = render::CudaVolumeStorage::Texture;
  e = render::cudaMemoryEstimate(v.dims(), v.type(), o);
  EXPECT_EQ(itemBytes(e, "volume texture"), v.byteSize());
  EXPECT_EQ(itemBytes(e, "gradient texture"), itemBytes(e, "gradients"));
  // int32 volumes go up as float32 (same size); on-the-fly gradients hold no grid.
  o = {};
  e = render::cudaMemoryEstimate({10, 20, 30}, VoxelType::Int32, o);
  EXPECT_EQ(itemBytes(e, "volume"), 6000u * 4);
  EXPECT_EQ(itemBytes(e, "gradients"), 0u);
}

// Refused over min(cap, the device's free memory), naming the tighter one; the precomputed
// gradients are dropped first when the rest fits.
TEST(MemCap, CudaPlanRefusesOverTheCapOrTheFreeDeviceMemory) {
  const Volume v({64, 64, 64}, VoxelType::Int16);
  render::CudaRendererOptions o;
  const std::uint64_t need = render::cudaMemoryEstimate(v.dims(), v.type(), o).total();
  const std::string gpu = "CUDA device 0 (fake)";
  auto plan = [&](std::uint64_t freeBytes) {
    return render::planCudaMemory(v.dims(), v.type(), o, freeBytes, gpu, "head.nii.gz");
  };
  EXPECT_EQ(plan(need).estimate.total(), need);  // exactly what is free: fits
  std::string field;
  std::string msg = refusal([&] { plan(need - 1); }, &field);
  EXPECT_EQ(field, "device memory");
  EXPECT_NE(msg.find("head.nii.gz"), std::string::npos) << msg;
  EXPECT_EQ(need, 524288u + 7168 + 3014720);  // volume, bricks, tables
  EXPECT_NE(msg.find("rendering on the GPU needs 3.4 MiB (volume 524288 bytes + skipping bricks 7168 bytes + tables 2.9 MiB)"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("free on CUDA device 0 (fake)"), std::string::npos) << msg;
  // A cap below the free memory is the limit: the user's, named as --mem-cap-gib.
  o.memoryCap = need - 1;
  msg = refusal([&] { plan(std::uint64_t(80) << 30); }, &field);
  EXPECT_EQ(field, "memory");
  EXPECT_NE(msg.find("over the memory cap of 3.4 MiB (--mem-cap-gib)"), std::string::npos) << msg;
  o.memoryCap = need;
  EXPECT_EQ(plan(std::uint64_t(80) << 30).estimate.total(), need);
  // The gradient grid (2 MiB) does not fit, the rest does: shading on the fly.
  o.gradients = render::GradientMode::Precomputed;
  const render::CudaMemoryPlan p = plan(std::uint64_t(80) << 30);
  EXPECT_EQ(p.gradients, render::GradientMode::OnTheFly);
  EXPECT_EQ(p.estimate.total(), need);
  o.memoryCap = 0;
  EXPECT_EQ(plan(std::uint64_t(80) << 30).gradients, render::GradientMode::Precomputed);
  // A frame buffer that grows past the limit: 4 bytes a pixel.
  EXPECT_EQ(render::cudaImageBytes(1920, 1080), 1920u * 1080 * 4);
  msg = refusal([&] { render::checkCudaImage(need, 0, render::cudaImageBytes(1024, 1024), need + 1000, 1u << 30, gpu); });
  EXPECT_NE(msg.find("image 4.0 MiB"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(--mem-cap-gib)"), std::string::npos) << msg;
  msg = refusal([&] { render::checkCudaImage(need, 0, render::cudaImageBytes(1024, 1024), 0, 1u << 20, gpu); }, &field);
  EXPECT_EQ(field, "device memory");
  EXPECT_NE(msg.find("the frame buffer needs 4.0 MiB"), std::string::npos) << msg;
  // Shrinking or keeping the size allocates nothing: no check.
  EXPECT_EQ(refusal([&] { render::checkCudaImage(need, 1u << 22, 1u << 20, 1, 0, gpu); }), "");
}

// The viewer's two renderers (frames and picking) share the cap with the volume: refused before
// the render thread exists, with the figure.
TEST(MemCap, ViewerRenderersShareTheCap) {
  app::Scene scene;
  scene.volume = std::make_shared<const Volume>(test::shellVolume(48, {0.95, 0.85, 0.75}, {-1000, 40, 1200, 35}));
  const std::uint64_t table = render::kRendererTableAllowance, volume = scene.volume->byteSize();
  // Room for one renderer's tables, not two.
  std::string msg =
      refusal([&] { app::makeViewerRenderers(scene, 1, render::SimdLevel::Auto, volume + table + table / 2); });
  EXPECT_NE(msg.find("the viewer needs "), std::string::npos) << msg;
  EXPECT_NE(msg.find("(volume 221184 bytes + 3D view's renderer 16."), std::string::npos) << msg;
  EXPECT_NE(msg.find(" + picking renderer 16."), std::string::npos) << msg;
  // Room for neither's tables: the picker's own refusal, with the whole cap.
  msg = refusal([&] { app::makeViewerRenderers(scene, 1, render::SimdLevel::Auto, volume + table / 2); });
  EXPECT_NE(msg.find("rendering needs "), std::string::npos) << msg;
  EXPECT_NE(msg.find("tables 16.0 MiB), over the memory cap of 8.2 MiB"), std::string::npos) << msg;
  // Room for both (and their skipping grids, 123 KiB each) and 0.75 MiB more: the frames'
  // renderer gets what the picker leaves, so its gradient grid steps down from the records
  // (0.84 MiB) to the compact one.
  const std::uint64_t cap = volume + 2 * table + (1u << 20);
  app::ViewerRenderers r = app::makeViewerRenderers(scene, 1, render::SimdLevel::Auto, cap);
  ASSERT_TRUE(r.frames && r.picker);
  // Both renderers' data as planned (the frames' gradient grid included) and the volume.
  EXPECT_EQ(r.ownBytes, r.picker->ownBytes() + r.frames->ownBytes() + r.frames->plannedGradientBytes());
  EXPECT_LE(volume + r.ownBytes, cap);
  EXPECT_EQ(r.frames->plannedGradientBytes(),
            render::gradientGridBytes(render::GradientStorage::Compact, scene.volume->voxelCount()));
  // A movie's renderer (the Movie panel) gets what the two leave: here not its tables, so it is
  // refused before the file is made.
  EXPECT_EQ(app::capLeft(cap, r.ownBytes), cap - r.ownBytes);
  EXPECT_EQ(app::capLeft(cap, cap + 1), 1u);
  EXPECT_EQ(app::capLeft(0, r.ownBytes), 0u);
  const std::filesystem::path movie = test::scratchDir() / "turntable.mp4";
  msg = refusal([&] {
    app::recordMovie(movie, app::turntableStates(app::ViewState{}, 2), app::RenderSnapshot{}, render::Projection{},
                     scene.volume, false, 64, 64, 25, 1, {}, app::capLeft(cap, r.ownBytes));
  });
  EXPECT_NE(msg.find("rendering needs "), std::string::npos) << msg;
  EXPECT_FALSE(std::filesystem::exists(movie));
  // No cap: each renderer's default budget.
  EXPECT_NO_THROW(app::makeViewerRenderers(scene, 1, render::SimdLevel::Auto, 0));
}
