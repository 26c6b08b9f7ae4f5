#!/usr/bin/env bash
# Configure and build LayerLens into build/ (or $LAYERLENS_BUILD). Extra args go to cmake.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LAYERLENS_BUILD:-$root/build}"
jobs="${LAYERLENS_JOBS:-$(nproc)}"
launcher=()
# ccache, where installed, makes rebuilds in other checkouts cheap (paths relative to the checkout).
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(dirname "$root")}"
fi
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="${LAYERLENS_BUILD_TYPE:-Release}" "${launcher[@]}" "$@" >/dev/null
cmake --build "$build" -j "$jobs"
