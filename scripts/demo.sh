#!/usr/bin/env bash
# Quick-start command 1: set up (as root), build, and run the main job on the sample scans that
# setup installs: Colin27 T1 (mricron-data) and the Cranium head CT (invesalius-examples).
#   1. layerlens info        both scans
#   2. layerlens mri         Colin27 T1 -> brain mask, tissue labels, layered volume, QC picture
#   3. layerlens figures     the paper's Fig. 6 (CT layers in the lens) and Fig. 7 (MRI layers)
#   4. layerlens render      a CT turntable (8 frames) for a movie
# Outputs go to out/demo/ (or $LAYERLENS_DEMO_OUT).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ "$(id -u)" -eq 0 ]; then bash "$root/scripts/setup.sh"; fi
bash "$root/scripts/build.sh"
build="${LAYERLENS_BUILD:-$root/build}"
ll="$build/bin/layerlens"
out="${LAYERLENS_DEMO_OUT:-$root/out/demo}"
mkdir -p "$out"
MRI=/usr/share/mricron/templates/ch2.nii.gz
CT=/usr/share/doc/invesalius-examples/examples/Cranium.inv3
for f in "$MRI" "$CT"; do
  [ -e "$f" ] || { echo "demo: missing sample scan $f (run as root so setup.sh installs it)" >&2; exit 2; }
done
echo "== 1/4 layerlens info" >&2
"$ll" info "$MRI" "$CT" | tee "$out/info.txt"
echo "== 2/4 layerlens mri (Colin27 T1 -> layered brain)" >&2
"$ll" mri "$MRI" -o "$out/colin27_mri"
echo "== 3/4 layerlens figures (Fig. 6 CT, Fig. 7 MRI)" >&2
"$ll" figures --ct "$CT" --mri "$out/colin27_mri" -o "$out/figures"
echo "== 4/4 layerlens render (CT turntable)" >&2
"$ll" render "$CT" --view anterior --size 512x512 --frames 8 -o "$out/ct_turntable"
echo "demo: done. Open $out/figures/index.html (contact sheet: $out/figures/figures.png)," >&2
echo "      the MRI QC picture $out/colin27_mri/qc.png and the turntable in $out/ct_turntable/." >&2
