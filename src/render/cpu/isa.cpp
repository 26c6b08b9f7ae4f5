#include "render/cpu/isa.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "core/error.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

namespace ll::render {

const char* simdLevelName(SimdLevel s) { return nameOf(kSimdLevelNames, s); }

IsaSupport cpuIsaSupport() {
  IsaSupport s;
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  s.avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2") &&
           __builtin_cpu_supports("f16c");
  s.avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx2") &&
             __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2");
#endif
  return s;
}

IsaSupport buildIsaSupport() {
  IsaSupport s;
#if defined(LAYERLENS_HAVE_AVX2_TILES)
  s.avx2 = true;
#endif
#if defined(LAYERLENS_HAVE_AVX512_TILES)
  s.avx512 = true;
#endif
  return s;
}

IsaQuery IsaQuery::current() {
  IsaQuery q;
  q.cpu = cpuIsaSupport();
  q.build = buildIsaSupport();
  if (const char* e = std::getenv("LAYERLENS_ISA"); e && *e) q.env = e;
  return q;
}

std::string isaList(const IsaSupport& cpu, const IsaSupport& build) {
  std::string s;
  for (SimdLevel l : {SimdLevel::Scalar, SimdLevel::Avx2, SimdLevel::Avx512})
    if (cpu.has(l) && build.has(l)) s += std::string(s.empty() ? "" : ", ") + simdLevelName(l);
  return s;
}

SimdLevel resolveIsa(SimdLevel requested, const IsaQuery& q) {
  std::string field = "--isa";
  if (requested == SimdLevel::Auto && q.env) {
    field = "LAYERLENS_ISA";
    requested = parseName(kSimdLevelNames, *q.env, field);
  }
  const SimdLevel best = SimdLevel(std::min(int(q.cpu.best()), int(q.build.best())));
  if (requested == SimdLevel::Auto) return best;
  const std::string name = simdLevelName(requested);
  if (!q.cpu.has(requested))
    throw InputError("", field,
                     "this CPU (" + cpuModelName() + ") has no " + name + "; it runs " + isaList(q.cpu, q.build));
  if (!q.build.has(requested))
    throw InputError("", field,
                     "this build has no " + name + " tile code (LAYERLENS_SIMD); it runs " + isaList(q.cpu, q.build));
  return requested;
}

SimdLevel detectSimdLevel() {
  IsaQuery q = IsaQuery::current();
  q.env.reset();
  return resolveIsa(SimdLevel::Auto, q);
}

std::string cpuModelName() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0)
      if (auto colon = line.find(':'); colon != std::string::npos) {
        std::size_t b = line.find_first_not_of(" \t", colon + 1);
        if (b != std::string::npos) return line.substr(b);
      }
#if defined(__x86_64__) || defined(__i386__)
  // No /proc (another OS, a sandbox): the brand string, leaves 0x80000002..4 of cpuid.
  unsigned int r[12] = {};
  if (__get_cpuid_max(0x80000000u, nullptr) >= 0x80000004u) {
    for (unsigned int i = 0; i < 3; ++i) __get_cpuid(0x80000002u + i, &r[4 * i], &r[4 * i + 1], &r[4 * i + 2], &r[4 * i + 3]);
    char brand[49] = {};
    std::memcpy(brand, r, 48);
    std::string s(brand);
    const auto b = s.find_first_not_of(' ');
    if (b != std::string::npos) return s.substr(b);
  }
#endif
  return "unknown";
}

}  // namespace ll::render
