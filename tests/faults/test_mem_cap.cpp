// --mem-cap-gib (issue 19, item 5): every command that reads a volume refuses, before
// allocating, what would need more than the cap: the volume itself (the readers), the renderer's
// tables (render/cpu/cpu_renderer_memory.cpp) and the MRI pipeline's buffers (mri/footprint.hpp), with
// exit 2 and the figure it would need.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/error.hpp"
#include "io/volume_io.hpp"
#include "mri/footprint.hpp"
#include "mri/grid.hpp"
#include "mri/pipeline.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "render/cpu/cpu_renderer.hpp"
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
  const std::string out = (test::scratchDir() / "out").string();
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"info " + in + " --mem-cap-gib " + tiny, "memory cap"},
      {"convert " + in + " -o " + out + ".nii.gz --mem-cap-gib " + tiny, "memory cap"},
      {"tf show --volume " + in + " --mem-cap-gib " + tiny, "memory cap"},
      {"render " + in + " -o " + out + ".png --mem-cap-gib " + tiny, "memory cap"},
      {"render " + in + " -o " + out + ".png --mem-cap-gib " + roomy, "rendering needs "},
      {"bench " + in + " --frames 1 --mem-cap-gib " + roomy, "rendering needs "},
      {"mri " + in + " -o " + out + " --mem-cap-gib " + tiny, "memory cap"},
      {"mri " + in + " -o " + out + " --mem-cap-gib " + roomy, "the MRI pipeline needs "},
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
