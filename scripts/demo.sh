#!/usr/bin/env bash
# Quick-start command 1: set up (as root), build, and run the main job on the sample scans
# that setup installs (Colin27 T1 from mricron-data, the Cranium CT from invesalius-examples).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ "$(id -u)" -eq 0 ]; then bash "$root/scripts/setup.sh"; fi
bash "$root/scripts/build.sh"
build="${LAYERLENS_BUILD:-$root/build}"
ll="$build/src/app/cli/layerlens"
out="${LAYERLENS_DEMO_OUT:-$root/out/demo}"
mkdir -p "$out"
MRI=/usr/share/mricron/templates/ch2.nii.gz
CT=/usr/share/doc/invesalius-examples/examples/Cranium.inv3
echo "== layerlens info" >&2
"$ll" info "$MRI" "$CT"
echo "demo outputs in $out" >&2
