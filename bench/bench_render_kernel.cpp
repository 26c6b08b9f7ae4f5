// Google Benchmark for the kernel's pieces: trilinear sampling, classification, gradients
// (precomputed vs on the fly) and the whole march on the head phantom (single thread).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "core/volume.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "render/common/step_tables.hpp"
#include "render/kernel/camera_setup.hpp"
#include "render/kernel/classifier.hpp"
#include "render/kernel/march.hpp"
#include "render/kernel/sampler.hpp"
#include "transfer/baked_tf.hpp"

namespace {

using namespace ll;
using namespace ll::render;

constexpr int kN = 128;

std::shared_ptr<const Volume> phantom() {
  static std::shared_ptr<const Volume> vol = [] {
    auto v = std::make_shared<Volume>(Dims{kN, kN, kN}, VoxelType::Int16, Mat4::identity());
    auto* d = v->dataAs<std::int16_t>();
    std::mt19937 rng(3);
    std::normal_distribution<double> g(0, 20);
    for (int k = 0; k < kN; ++k)
      for (int j = 0; j < kN; ++j)
        for (int i = 0; i < kN; ++i) {
          double x = (i - 63.5) / 54, y = (j - 63.5) / 60, z = (k - 63.5) / 50;
          double e = std::sqrt(x * x + y * y + z * z);
          double val = e < 1 ? (e < 0.9 ? (e < 0.8 ? 30 : 1200) : 40) : -1000;
          d[v->index(i, j, k)] = std::int16_t(val + g(rng));
        }
    return std::shared_ptr<const Volume>(std::move(v));
  }();
  return vol;
}

TransferFunction ctTf() {
  TransferFunction tf;
  tf.bands.push_back(Band{"skin", Trapezoid{-600, -400, -150, 50, 0.9f, 0.62f, 0.52f, 0.03f}});
  tf.bands.push_back(Band{"bone", Trapezoid{250, 600, 2000, 3100, 1.f, 0.97f, 0.9f, 0.8f}});
  return tf;
}

std::vector<Vec3f> randomPoints(int n) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.f, float(kN - 1));
  std::vector<Vec3f> p(static_cast<std::size_t>(n));
  for (auto& q : p) q = Vec3f{u(rng), u(rng), u(rng)};
  return p;
}

void BM_SampleTrilinearInt16(benchmark::State& st) {
  auto v = phantom();
  TrilinearSampler<std::int16_t> s{v->dataAs<std::int16_t>(), GridShape{kN, kN, kN}, 1.f, 0.f, {}};
  auto pts = randomPoints(4096);
  for (auto _ : st) {
    float acc = 0;
    for (const auto& p : pts) acc += s.sample(p);
    benchmark::DoNotOptimize(acc);
  }
  st.SetItemsProcessed(st.iterations() * int64_t(pts.size()));
}
BENCHMARK(BM_SampleTrilinearInt16);

// Along a ray (coherent access, as in the march).
void BM_SampleAlongRay(benchmark::State& st) {
  auto v = phantom();
  TrilinearSampler<std::int16_t> s{v->dataAs<std::int16_t>(), GridShape{kN, kN, kN}, 1.f, 0.f, {}};
  for (auto _ : st) {
    float acc = 0;
    for (int i = 0; i < 4096; ++i) acc += s.sample(Vec3f{10.f + i * 0.025f, 60.3f + i * 0.01f, 64.7f});
    benchmark::DoNotOptimize(acc);
  }
  st.SetItemsProcessed(st.iterations() * 4096);
}
BENCHMARK(BM_SampleAlongRay);

void BM_Classify(benchmark::State& st) {
  BakedTf baked(ctTf(), -1100.f, 3000.f);
  StepTables tables(baked.view(), 0.5f);
  TfClassifier c{tables.view(), tables.range(), nullptr};
  auto pr = c.forRay(RayContext{});
  std::vector<float> vals(4096);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1100.f, 3000.f);
  for (auto& x : vals) x = u(rng);
  for (auto _ : st) {
    float acc = 0;
    for (float x : vals) acc += pr.classify(x, 0.f).a;
    benchmark::DoNotOptimize(acc);
  }
  st.SetItemsProcessed(st.iterations() * int64_t(vals.size()));
}
BENCHMARK(BM_Classify);

void BM_GradientOnTheFly(benchmark::State& st) {
  auto v = phantom();
  TrilinearSampler<std::int16_t> s{v->dataAs<std::int16_t>(), GridShape{kN, kN, kN}, 1.f, 0.f, {}};
  s.modelGradFromVoxelGrad.m[0][0] = s.modelGradFromVoxelGrad.m[1][1] = s.modelGradFromVoxelGrad.m[2][2] = 1.f;
  auto pts = randomPoints(4096);
  for (auto _ : st) {
    float acc = 0;
    for (const auto& p : pts) acc += s.gradient(p).x;
    benchmark::DoNotOptimize(acc);
  }
  st.SetItemsProcessed(st.iterations() * int64_t(pts.size()));
}
BENCHMARK(BM_GradientOnTheFly);

void BM_GradientPrecomputed(benchmark::State& st) {
  auto v = phantom();
  std::vector<std::int16_t> g(std::size_t(kN) * kN * kN * 4, 100);
  PrecomputedGradientSampler<std::int16_t> s{v->dataAs<std::int16_t>(), GridShape{kN, kN, kN}, 1.f, 0.f,
                                             GradientGridView{g.data(), 0.01f}};
  auto pts = randomPoints(4096);
  for (auto _ : st) {
    float acc = 0;
    for (const auto& p : pts) acc += s.gradient(p).x;
    benchmark::DoNotOptimize(acc);
  }
  st.SetItemsProcessed(st.iterations() * int64_t(pts.size()));
}
BENCHMARK(BM_GradientPrecomputed);

// Value and gradient from one packed record per voxel (int16 gx, gy, gz, value), as the shaded
// CPU march of an integer volume reads them.
void BM_SampleAndGradientPacked(benchmark::State& st) {
  auto v = phantom();
  std::vector<std::int16_t> g(std::size_t(kN) * kN * kN * 4, 100);
  const std::int16_t* d = v->dataAs<std::int16_t>();
  for (std::size_t i = 0; i < std::size_t(kN) * kN * kN; ++i) g[i * 4 + 3] = d[i];
  PackedSampler<std::int16_t> s{d, GridShape{kN, kN, kN}, 1.f, 0.f, GradientGridView{g.data(), 0.01f, true, 0.f}};
  auto pts = randomPoints(4096);
  for (auto _ : st) {
    float acc = 0;
    Vec3f gr;
    for (const auto& p : pts) acc += s.sampleWithGradient(p, gr) + gr.x;
    benchmark::DoNotOptimize(acc);
  }
  st.SetItemsProcessed(st.iterations() * int64_t(pts.size()));
}
BENCHMARK(BM_SampleAndGradientPacked);

// Whole frames through the CPU renderer (one thread): samples per second of the march.
void BM_MarchFrame(benchmark::State& st) {
  CpuRendererOptions o;
  o.threads = 1;
  o.simd = SimdLevel(st.range(0));
  o.gradients = GradientMode(st.range(1));
  const IsaQuery isa = IsaQuery::current();
  if (!isa.cpu.has(o.simd) || !isa.build.has(o.simd)) {  // the renderer would refuse it
    st.SkipWithError("SIMD level not available");
    return;
  }
  CpuRenderer r(phantom(), o);
  r.setTransferFunction(ctTf());
  RenderSettings s;
  Camera cam = makeViewCamera(ViewSpec{.azimuthDeg = 25, .elevationDeg = 10, .width = 128, .height = 128}, r.geometry());
  Image img;
  r.render(cam, s, img);  // builds the gradients
  std::uint64_t samples = 0;
  for (auto _ : st) samples += r.render(cam, s, img).samples;
  st.SetItemsProcessed(int64_t(samples));
  st.SetLabel(std::string(simdLevelName(r.simdLevel())) + (o.gradients == GradientMode::Precomputed ? "/precomputed" : "/onthefly"));
}
BENCHMARK(BM_MarchFrame)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
