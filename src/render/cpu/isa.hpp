#pragma once
// The instruction set of the CPU backend's tile code, and the one place it is chosen.
//
// Every front end (the CLI's --isa, the viewer's --isa, the Python `simd=` argument) passes what
// the user asked for to CpuRenderer, whose constructor calls resolveIsa(): an explicit request
// wins, otherwise the environment variable LAYERLENS_ISA=scalar|avx2|avx512 (for comparisons and
// for mixed clusters: one job script, every node on the same code path), otherwise the best
// level this CPU and this build support. A level the CPU or the build lacks is refused with an
// ll::InputError that says what the CPU has (the CLI prints it and exits 2), never clamped.
//
//   auto isa = ll::render::resolveIsa(ll::render::SimdLevel::Avx2);  // InputError on a CPU without AVX2
#include <optional>
#include <string>

#include "core/names.hpp"

namespace ll::render {

enum class SimdLevel : int { Auto = -1, Scalar = 0, Avx2 = 1, Avx512 = 2 };
const char* simdLevelName(SimdLevel s);
inline constexpr NameEntry<SimdLevel> kSimdLevelNames[] = {
    {"auto", SimdLevel::Auto}, {"scalar", SimdLevel::Scalar}, {"avx2", SimdLevel::Avx2}, {"avx512", SimdLevel::Avx512}};

// Which tile bodies can run: on a CPU (its features) or in a build (the units compiled in).
struct IsaSupport {
  bool avx2 = false;    // AVX2 + FMA + BMI2 + F16C (the ray packets' binary16 table)
  bool avx512 = false;  // AVX-512 F/BW/DQ/VL + AVX2 + FMA + BMI2
  bool has(SimdLevel s) const { return s == SimdLevel::Scalar || (s == SimdLevel::Avx2 && avx2) || (s == SimdLevel::Avx512 && avx512); }
  SimdLevel best() const { return avx512 ? SimdLevel::Avx512 : avx2 ? SimdLevel::Avx2 : SimdLevel::Scalar; }
};

// What resolveIsa() decides from; current() reads this machine (cpuid), this build and
// LAYERLENS_ISA. Tests pass a made-up one (an AVX2-only CPU, a scalar-only build).
struct IsaQuery {
  IsaSupport cpu;
  IsaSupport build;
  std::optional<std::string> env;  // LAYERLENS_ISA's value when set and not empty
  static IsaQuery current();
};

IsaSupport cpuIsaSupport();    // this CPU
IsaSupport buildIsaSupport();  // the tile units compiled into this build (LAYERLENS_SIMD)

// The level a renderer uses for `requested` (see the top of this file). Throws ll::InputError
// (field "--isa", or "LAYERLENS_ISA" for the environment's value) for an unknown name or a level
// the CPU or the build lacks, naming the CPU model and the levels that would run.
SimdLevel resolveIsa(SimdLevel requested, const IsaQuery& query = IsaQuery::current());

// The best level this build and this CPU support (resolveIsa(Auto) without the environment).
SimdLevel detectSimdLevel();

// "scalar, avx2": the levels `cpu` and `build` both have, for messages.
std::string isaList(const IsaSupport& cpu, const IsaSupport& build);

// The CPU's model name ("AMD EPYC 7B13", from /proc/cpuinfo, else cpuid's brand string, else
// "unknown"), for benchmark reports.
std::string cpuModelName();

}  // namespace ll::render
