#!/usr/bin/env bash
# Quick-start command 2: set up (as root), build, and run every test.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ "$(id -u)" -eq 0 ]; then bash "$root/scripts/setup.sh"; fi
bash "$root/scripts/build.sh" -DLAYERLENS_WERROR=ON "$@"
build="${LAYERLENS_BUILD:-$root/build}"
export LAYERLENS_DATA="${LAYERLENS_DATA:-$root/../shared/data}"
cd "$build"
if command -v xvfb-run >/dev/null 2>&1 && [ -z "${DISPLAY:-}" ]; then
  xvfb-run -a -s "-screen 0 1280x1024x24" ctest --output-on-failure -j "${LAYERLENS_JOBS:-$(nproc)}"
else
  ctest --output-on-failure -j "${LAYERLENS_JOBS:-$(nproc)}"
fi
