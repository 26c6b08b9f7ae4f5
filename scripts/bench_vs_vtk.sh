#!/usr/bin/env bash
# Side-by-side timing of `layerlens bench` and VTK 9.1's vtkFixedPointVolumeRayCastMapper (the
# harness in $LAYERLENS_DATA/../baselines/vtk), interleaved run by run on the same machine, same volume,
# same trapezoids, same image size, step, threads and shading. Prints a Markdown table.
#
#   scripts/bench_vs_vtk.sh [BUILD_DIR]          (default build-render, then build)
#   env: REPS=2 FRAMES=24 THREADS=2 SIZE=512x512 VOLUME=... TF=... FROM=Y ZOOM=1 OUT=/tmp/bench_vs_vtk
#        CASES="on off"  (shading settings to compare)
#
# Needs: libvtk9-dev xvfb xauth libgl1-mesa-dri (see $LAYERLENS_DATA/../baselines/vtk/README.md); the VTK
# harness is built into $VTK_BENCH_BUILD (default /tmp/vtk_bench_build).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-}"
if [ -z "$BUILD" ]; then
  for b in "$ROOT/build-render" "$ROOT/build"; do [ -x "$b/bin/layerlens" ] && { BUILD="$b"; break; }; done
fi
LL="$BUILD/bin/layerlens"
[ -x "$LL" ] || { echo "bench_vs_vtk: no layerlens binary under '$BUILD'" >&2; exit 1; }
DATA="${LAYERLENS_DATA:-$ROOT/../shared/data}"
VTKDIR="${VTKDIR:-$DATA/../baselines/vtk}"
export VTK_BENCH_BUILD="${VTK_BENCH_BUILD:-/tmp/vtk_bench_build}"
REPS="${REPS:-2}"; FRAMES="${FRAMES:-24}"; THREADS="${THREADS:-2}"; SIZE="${SIZE:-512x512}"
VOLUME="${VOLUME:-$DATA/ct/invesalius_cranium0051_head_ct_hu.nii.gz}"
TF="${TF:-$VTKDIR/tf/ct_head_hu.txt}"
FROM="${FROM:-Y}"   # VTK's camera side; +Y is anterior for the LAS CT (our --view anterior)
VIEW="${VIEW:-anterior}"
CASES="${CASES:-on off}"
# The same framing on both sides: VTK's ResetCamera view scaled by ZOOM, and ours at the same zoom
# (our default view is zoomed 1.25 so a head fills the image; VTK's default is 1).
ZOOM="${ZOOM:-1}"
OUT="${OUT:-/tmp/bench_vs_vtk}"
mkdir -p "$OUT"
"$VTKDIR/run.sh" --build-only >/dev/null

median_of() { sort -g | awk 'NF {a[++n]=$1} END {if (n == 0) exit; if (n%2) print a[(n+1)/2]; else print (a[n/2]+a[n/2+1])/2}'; }

echo "# machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; load: $(cut -d' ' -f1-3 /proc/loadavg)" | tee "$OUT/summary.txt"
for shade in $CASES; do
  for rep in $(seq 1 "$REPS"); do
    "$VTKDIR/run.sh" "$VOLUME" --tf-file "$TF" --from "$FROM" --mapper fixedpoint --shade "$shade" --zoom "$ZOOM" \
        --size "$SIZE" --frames "$FRAMES" --threads "$THREADS" --sample 0.5 --quiet > "$OUT/vtk_${shade}_$rep.log" 2>&1 || true
    v=$(grep -o 'median_ms=[0-9.]*' "$OUT/vtk_${shade}_$rep.log" | tail -1 | cut -d= -f2)
    "$LL" --threads "$THREADS" bench "$VOLUME" --tf "$TF" --view "$VIEW" --zoom "$ZOOM" --shading "$shade" --step 0.5 \
        --size "$SIZE" --frames "$FRAMES" --json > "$OUT/ll_${shade}_$rep.json"
    l=$(grep -o '"median_ms":[0-9.e+-]*' "$OUT/ll_${shade}_$rep.json" | cut -d: -f2)
    # CPU ms per frame: VTK mean_ms x cpu_util (its log), ours cpu_ms_per_frame (bench --json).
    vc=$(grep -o 'mean_ms=[0-9.]* .*cpu_util=[0-9.]*' "$OUT/vtk_${shade}_$rep.log" | tail -1 |
         awk '{for (i = 1; i <= NF; i++) {split($i, kv, "="); m[kv[1]] = kv[2]} printf "%.1f", m["mean_ms"] * m["cpu_util"]}')
    lc=$(grep -o '"cpu_ms_per_frame":[0-9.e+-]*' "$OUT/ll_${shade}_$rep.json" | cut -d: -f2)
    echo "shade=$shade rep=$rep vtk_median_ms=${v:-NA} layerlens_median_ms=$l vtk_cpu_ms=${vc:-NA} layerlens_cpu_ms=$lc" | tee -a "$OUT/summary.txt"
  done
done
# Progressive (interactive) quality, ours only: half resolution, double step.
for rep in $(seq 1 "$REPS"); do
  "$LL" --threads "$THREADS" bench "$VOLUME" --tf "$TF" --view "$VIEW" --zoom "$ZOOM" --shading on --step 0.5 --coarse \
      --size "$SIZE" --frames "$FRAMES" --json > "$OUT/ll_coarse_$rep.json"
  l=$(grep -o '"median_ms":[0-9.e+-]*' "$OUT/ll_coarse_$rep.json" | cut -d: -f2)
  echo "shade=coarse rep=$rep vtk_median_ms=NA layerlens_median_ms=$l" | tee -a "$OUT/summary.txt"
done

echo
echo "| setting ($SIZE, step 0.5 voxel, $THREADS threads, $FRAMES-frame turntable) | VTK fixedpoint median ms | LayerLens median ms | VTK / LayerLens | VTK / LayerLens, CPU ms per frame |"
echo "|---|---|---|---|---|"
for shade in $CASES coarse; do
  v=$(grep "shade=$shade " "$OUT/summary.txt" | grep -o 'vtk_median_ms=[0-9.]*' | cut -d= -f2 | median_of || true)
  l=$(grep "shade=$shade " "$OUT/summary.txt" | grep -o 'layerlens_median_ms=[0-9.e+-]*' | cut -d= -f2 | median_of)
  label="Phong $shade"; [ "$shade" = coarse ] && label="progressive coarse (Phong on, 1/2 res, step 1.0)"
  vc=$(grep "shade=$shade " "$OUT/summary.txt" | grep -o 'vtk_cpu_ms=[0-9.]*' | cut -d= -f2 | median_of || true)
  lc=$(grep "shade=$shade " "$OUT/summary.txt" | grep -o 'layerlens_cpu_ms=[0-9.e+-]*' | cut -d= -f2 | median_of || true)
  if [ -n "$v" ]; then r=$(awk -v a="$v" -v b="$l" 'BEGIN{printf "%.2fx", a/b}'); else v="-"; r="-"; fi
  if [ -n "$vc" ] && [ -n "$lc" ]; then rc=$(awk -v a="$vc" -v b="$lc" 'BEGIN{printf "%.2fx (%.0f / %.0f)", a/b, a, b}'); else rc="-"; fi
  printf "| %s | %s | %.1f (%.1f fps) | %s | %s |\n" "$label" "$v" "$l" "$(awk -v b="$l" 'BEGIN{print 1000/b}')" "$r" "$rc"
done
