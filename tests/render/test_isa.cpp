// The ISA override (render/cpu/isa.hpp): requests, LAYERLENS_ISA and refusals, on made-up CPUs
// and builds (this machine's own features decide only the CpuRenderer case at the end).
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "core/error.hpp"
#include "core/volume.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "render/cpu/isa.hpp"

using namespace ll;
using namespace ll::render;

namespace {

IsaQuery query(IsaSupport cpu, IsaSupport build, const char* env = nullptr) {
  IsaQuery q;
  q.cpu = cpu;
  q.build = build;
  if (env) q.env = env;
  return q;
}
const IsaSupport kAvx2Cpu{.avx2 = true, .avx512 = false};
const IsaSupport kAvx512Cpu{.avx2 = true, .avx512 = true};
const IsaSupport kScalarOnly{};

// The InputError's message (the test fails when nothing or something else is thrown).
std::string refusal(SimdLevel requested, const IsaQuery& q) {
  try {
    (void)resolveIsa(requested, q);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "resolveIsa(" << simdLevelName(requested) << ") did not refuse";
  return {};
}

// Sets LAYERLENS_ISA for one scope.
struct ScopedIsaEnv {
  explicit ScopedIsaEnv(const char* v) {
    if (const char* old = std::getenv("LAYERLENS_ISA")) old_ = old, had_ = true;
    setenv("LAYERLENS_ISA", v, 1);
  }
  ~ScopedIsaEnv() {
    if (had_) setenv("LAYERLENS_ISA", old_.c_str(), 1);
    else unsetenv("LAYERLENS_ISA");
  }
  std::string old_;
  bool had_ = false;
};

}  // namespace

TEST(Isa, AutoIsTheBestTheCpuAndTheBuildBothHave) {
  EXPECT_EQ(resolveIsa(SimdLevel::Auto, query(kAvx512Cpu, kAvx512Cpu)), SimdLevel::Avx512);
  EXPECT_EQ(resolveIsa(SimdLevel::Auto, query(kAvx2Cpu, kAvx512Cpu)), SimdLevel::Avx2);
  EXPECT_EQ(resolveIsa(SimdLevel::Auto, query(kAvx512Cpu, kAvx2Cpu)), SimdLevel::Avx2);
  EXPECT_EQ(resolveIsa(SimdLevel::Auto, query(kAvx512Cpu, kScalarOnly)), SimdLevel::Scalar);
  EXPECT_EQ(resolveIsa(SimdLevel::Auto, query(kScalarOnly, kAvx512Cpu)), SimdLevel::Scalar);
}

TEST(Isa, ExplicitLevelsTheMachineHasAreKept) {
  for (SimdLevel l : {SimdLevel::Scalar, SimdLevel::Avx2, SimdLevel::Avx512})
    EXPECT_EQ(resolveIsa(l, query(kAvx512Cpu, kAvx512Cpu)), l) << simdLevelName(l);
  EXPECT_EQ(resolveIsa(SimdLevel::Scalar, query(kScalarOnly, kScalarOnly)), SimdLevel::Scalar);
}

TEST(Isa, RefusesWhatTheCpuLacksAndSaysWhatItHas) {
  const std::string m = refusal(SimdLevel::Avx512, query(kAvx2Cpu, kAvx512Cpu));
  EXPECT_NE(m.find("--isa"), std::string::npos) << m;
  EXPECT_NE(m.find("has no avx512"), std::string::npos) << m;
  EXPECT_NE(m.find("it runs scalar, avx2"), std::string::npos) << m;
  EXPECT_NE(m.find(cpuModelName()), std::string::npos) << m;
  const std::string s = refusal(SimdLevel::Avx2, query(kScalarOnly, kAvx512Cpu));
  EXPECT_NE(s.find("it runs scalar"), std::string::npos) << s;
  EXPECT_EQ(s.find("avx2,"), std::string::npos) << s;
}

TEST(Isa, RefusesWhatTheBuildLacks) {
  const std::string m = refusal(SimdLevel::Avx512, query(kAvx512Cpu, kAvx2Cpu));
  EXPECT_NE(m.find("this build has no avx512"), std::string::npos) << m;
  EXPECT_NE(m.find("it runs scalar, avx2"), std::string::npos) << m;
  (void)refusal(SimdLevel::Avx2, query(kAvx512Cpu, kScalarOnly));
}

TEST(Isa, EnvironmentAppliesToAutoOnly) {
  EXPECT_EQ(resolveIsa(SimdLevel::Auto, query(kAvx512Cpu, kAvx512Cpu, "scalar")), SimdLevel::Scalar);
  EXPECT_EQ(resolveIsa(SimdLevel::Auto, query(kAvx512Cpu, kAvx512Cpu, "avx2")), SimdLevel::Avx2);
  EXPECT_EQ(resolveIsa(SimdLevel::Auto, query(kAvx2Cpu, kAvx512Cpu, "auto")), SimdLevel::Avx2);
  // An explicit request (--isa) wins over the environment.
  EXPECT_EQ(resolveIsa(SimdLevel::Avx2, query(kAvx512Cpu, kAvx512Cpu, "scalar")), SimdLevel::Avx2);
}

TEST(Isa, EnvironmentRefusalsNameTheVariable) {
  const std::string m = refusal(SimdLevel::Auto, query(kAvx2Cpu, kAvx512Cpu, "avx512"));
  EXPECT_NE(m.find("LAYERLENS_ISA"), std::string::npos) << m;
  EXPECT_NE(m.find("has no avx512"), std::string::npos) << m;
  const std::string b = refusal(SimdLevel::Auto, query(kAvx512Cpu, kAvx512Cpu, "sse2"));
  EXPECT_NE(b.find("LAYERLENS_ISA"), std::string::npos) << b;
  EXPECT_NE(b.find("auto|scalar|avx2|avx512"), std::string::npos) << b;
  EXPECT_NE(b.find("'sse2'"), std::string::npos) << b;
}

TEST(Isa, CpuModelNameIsNotEmpty) { EXPECT_FALSE(cpuModelName().empty()); }

TEST(Isa, CpuRendererReadsTheEnvironment) {
  auto vol = std::make_shared<const Volume>(Volume(Dims{8, 8, 8}, VoxelType::UInt8));
  {
    ScopedIsaEnv env("scalar");
    EXPECT_EQ(CpuRenderer(vol, {.threads = 1}).simdLevel(), SimdLevel::Scalar);
    // An explicit level wins.
    if (detectSimdLevel() != SimdLevel::Scalar) {
      EXPECT_EQ(CpuRenderer(vol, {.threads = 1, .simd = SimdLevel::Avx2}).simdLevel(), SimdLevel::Avx2);
    }
  }
  {
    ScopedIsaEnv env("bogus");
    EXPECT_THROW(CpuRenderer(vol, {.threads = 1}), InputError);
  }
  ScopedIsaEnv unset("auto");
  EXPECT_EQ(CpuRenderer(vol, {.threads = 1}).simdLevel(), detectSimdLevel());
}
