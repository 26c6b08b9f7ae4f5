#!/usr/bin/env bash
# ThreadSanitizer run of the threaded parts: the live hand stream against the fault-injecting
# service (ll_test_leap), the controller (ll_test_controller), the viewer core's render worker
# (test_viewer_core, a fake renderer) and all of them together with the real CPU renderer and its
# TBB threads (ll_test_viewer_threads: hand stream, GUI loop, render worker, picks; a 64^3
# phantom at 64 x 64). Builds only those test targets into build-tsan/ (or $LAYERLENS_BUILD) and
# runs them with halt_on_error: any race report fails the run.
# Viewer GUI, CUDA, Python and benchmarks are off: they are not what races here, and the build
# time of the sanitized tree is what CI pays for.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LAYERLENS_BUILD:-$root/build-tsan}"
jobs="${LAYERLENS_JOBS:-$(nproc)}"
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(dirname "$root")}"
fi
# -O1 -g1: TSan's reports need the line numbers; the instrumented code is several times slower
# than Release anyway. No -Werror here: GCC 12 warns (-Wtsan) about fences in third-party headers.
flags="-fsanitize=thread -fno-omit-frame-pointer -O1 -g1"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" \
  "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_C_FLAGS=$flags" "-DCMAKE_CXX_FLAGS_RELEASE=-DNDEBUG" \
  -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread -DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread \
  -DLAYERLENS_SANITIZE=OFF -DLAYERLENS_BENCH=OFF -DLAYERLENS_CUDA=OFF -DLAYERLENS_VIEWER=OFF \
  -DLAYERLENS_PYTHON=OFF -DLAYERLENS_SIMD=AVX2 "$@" >/dev/null
targets=(ll_test_leap ll_test_controller test_viewer_core ll_test_viewer_threads)
cmake --build "$build" -j "$jobs" --target "${targets[@]}"
export LAYERLENS_DATA="${LAYERLENS_DATA:-$root/../shared/data}"
# scripts/tsan.supp: what TSan cannot judge in Debian's uninstrumented oneTBB (the reasons are in
# the file). history_size=7: the longest access history, so that the other side of a report has
# its stack (and a suppression can see it ran on a TBB thread).
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:history_size=7:suppressions=$root/scripts/tsan.supp}"
cd "$build"
# ctest runs the tests one process each (gtest_discover_tests), like the other builds.
ctest --output-on-failure -j "$jobs" -R '^(LiveLoopback|LeapFaults|Controller|ReplaySession|ViewState|RenderWorker|ViewerOptions|ViewMapping|ViewerThreads)\.'
