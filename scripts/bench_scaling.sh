#!/usr/bin/env bash
# Frame time against image size and volume size: `layerlens bench` and VTK 9.1's
# vtkFixedPointVolumeRayCastMapper (the harness in $LAYERLENS_DATA/../baselines/vtk, as
# scripts/bench_vs_vtk.sh runs it) side by side, interleaved run by run on this machine. The
# shared head CT is resampled (trilinear, over the same physical extent, so the head stays the
# same size in mm and only the voxel count grows) to N^3 for each N of VOLS; each resampled
# volume lives in $TMP_DIR only while its runs last. Prints a Markdown table (and writes it to
# $OUT/table.md).
#
#   scripts/bench_scaling.sh [BUILD_DIR]              (default build-render, then build)
#   env: VOLS="128 256 384 512 640" SIZES="256 512 768 1024" FRAMES=3 WARMUP=1 THREADS=2 REPS=1
#        VTK=1 (0: ours only)  ISA= (LAYERLENS_ISA for our runs; empty: the best the CPU has)
#        SHADE=on  VOLUME=<the shared CT>  TF=<harness ct_head_hu.txt>  OUT=/tmp/bench_scaling
#        TMP_DIR=/tmp  LAYERLENS_DATA=../shared/data  VTKDIR=$LAYERLENS_DATA/../baselines/vtk
#        TABLE_ONLY=1: no runs, the table from $OUT/runs.txt (e.g. of a run stopped part way)
#
# Needs /usr/bin/python3 with numpy and nibabel (python3-numpy, python3-nibabel) for the
# resampling, and for VTK the harness's packages (libvtk9-dev xvfb xauth libgl1-mesa-dri).
# Frame counts are small on purpose: a 640^3 volume at 1024^2 takes seconds a frame in VTK.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-}"
if [ -z "$BUILD" ]; then
  for b in "$ROOT/build-render" "$ROOT/build"; do [ -x "$b/bin/layerlens" ] && { BUILD="$b"; break; }; done
fi
LL="$BUILD/bin/layerlens"
[ -x "$LL" ] || { echo "bench_scaling: no layerlens binary under '$BUILD'" >&2; exit 1; }
DATA="${LAYERLENS_DATA:-$ROOT/../shared/data}"
VTKDIR="${VTKDIR:-$(dirname "$DATA")/baselines/vtk}"   # the harness beside the shared data
export VTK_BENCH_BUILD="${VTK_BENCH_BUILD:-/tmp/vtk_bench_build}"
VOLS="${VOLS:-128 256 384 512 640}"; SIZES="${SIZES:-256 512 768 1024}"
FRAMES="${FRAMES:-3}"; WARMUP="${WARMUP:-1}"; THREADS="${THREADS:-2}"; REPS="${REPS:-1}"
VTK="${VTK:-1}"; ISA="${ISA:-}"; SHADE="${SHADE:-on}"
VOLUME="${VOLUME:-$DATA/ct/invesalius_cranium0051_head_ct_hu.nii.gz}"
TF="${TF:-$VTKDIR/tf/ct_head_hu.txt}"
FROM=Y VIEW=anterior   # the same framing as scripts/bench_vs_vtk.sh (+Y is anterior for this LAS CT)
ZOOM="${ZOOM:-1}"      # on both sides (our default view zooms 1.25; VTK's ResetCamera view is 1)
OUT="${OUT:-/tmp/bench_scaling}"; TMP_DIR="${TMP_DIR:-/tmp}"
PY=/usr/bin/python3    # Debian's, with numpy and nibabel
TABLE_ONLY="${TABLE_ONLY:-0}"
mkdir -p "$OUT"
if [ "$TABLE_ONLY" != 1 ]; then
  : > "$OUT/runs.txt"
  if [ "$VTK" = 1 ]; then "$VTKDIR/run.sh" --build-only >/dev/null; fi
fi

# Resamples $1 to $2^3 voxels into $3 (uncompressed NIfTI: read fast by both programs).
# Separable linear interpolation (= trilinear) one axis at a time, voxel centres mapped over the
# same extent (x_in = (i + 0.5) n / N - 0.5, clamped), the affine scaled to match; the last axis
# is written slab by slab into the int16 result so the peak stays near 2x the output's bytes.
resample() {
  "$PY" - "$1" "$2" "$3" <<'PYEOF'
import sys
import numpy as np
import nibabel as nib
src, n_out, dst = sys.argv[1], int(sys.argv[2]), sys.argv[3]
img = nib.load(src)
a = np.asanyarray(img.dataobj).astype(np.float32)  # scaled values (HU)
def axis_weights(n, N):
    x = np.clip((np.arange(N) + 0.5) * n / N - 0.5, 0, n - 1)
    i0 = np.floor(x).astype(np.int64)
    i1 = np.minimum(i0 + 1, n - 1)
    return i0, i1, (x - i0).astype(np.float32)
def along(a, axis, N):
    i0, i1, w = axis_weights(a.shape[axis], N)
    shape = [1, 1, 1]; shape[axis] = N
    w = w.reshape(shape)
    return np.take(a, i0, axis=axis) * (1 - w) + np.take(a, i1, axis=axis) * w
shape_in = a.shape
a = along(a, 0, n_out)
a = along(a, 1, n_out)
out = np.empty((n_out, n_out, n_out), dtype=np.int16)
i0, i1, w = axis_weights(shape_in[2], n_out)
for z in range(0, n_out, 32):
    zs = slice(z, min(z + 32, n_out))
    v = a[:, :, i0[zs]] * (1 - w[zs]) + a[:, :, i1[zs]] * w[zs]
    out[:, :, zs] = np.clip(np.rint(v), -32768, 32767).astype(np.int16)
del a
scale = np.array(shape_in, dtype=np.float64) / n_out
m = np.eye(4)
m[:3, :3] = np.diag(scale)
m[:3, 3] = 0.5 * scale - 0.5
affine = img.affine @ m
o = nib.Nifti1Image(out, affine)
o.set_qform(affine, code=int(img.header["qform_code"]) or 1)
o.set_sform(affine, code=int(img.header["sform_code"]) or 1)
o.header.set_xyzt_units(*img.header.get_xyzt_units())
nib.save(o, dst)
PYEOF
}

median_of() { sort -g | awk 'NF {a[++n]=$1} END {if (n == 0) exit; if (n%2) print a[(n+1)/2]; else print (a[n/2]+a[n/2+1])/2}'; }
json_num() { grep -o "\"$1\":[0-9.e+-]*" "$2" | head -1 | cut -d: -f2; }
json_str() { grep -o "\"$1\":\"[^\"]*\"" "$2" | head -1 | cut -d: -f2- | tr -d '"'; }

CPU_MODEL="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
if [ "$TABLE_ONLY" != 1 ]; then
echo "# machine: $CPU_MODEL, $(nproc) cores, $(free -g | awk '/Mem:/ {print $2}') GiB; load at start: $(cut -d' ' -f1-3 /proc/loadavg)" | tee "$OUT/summary.txt"
for n in $VOLS; do
  vol="$TMP_DIR/bench_scaling_ct_${n}.nii"
  t0=$(date +%s)
  resample "$VOLUME" "$n" "$vol"
  echo "# resampled to ${n}^3 in $(( $(date +%s) - t0 )) s ($(du -m "$vol" | cut -f1) MB)" | tee -a "$OUT/summary.txt"
  for s in $SIZES; do
    for rep in $(seq 1 "$REPS"); do
      # Ours, then VTK: interleaved, so a change in the machine's load hits both.
      j="$OUT/ll_${n}_${s}_$rep.json"
      LAYERLENS_ISA="$ISA" "$LL" --threads "$THREADS" -q bench "$vol" --tf "$TF" --view "$VIEW" --zoom "$ZOOM" --shading "$SHADE" \
          --step 0.5 --size "$s" --frames "$FRAMES" --warmup "$WARMUP" --json > "$j"
      l=$(json_num median_ms "$j"); lc=$(json_num cpu_ms_per_frame "$j"); mb=$(json_num renderer_bytes "$j")
      v=NA; vc=NA
      if [ "$VTK" = 1 ]; then
        log="$OUT/vtk_${n}_${s}_$rep.log"
        "$VTKDIR/run.sh" "$vol" --tf-file "$TF" --from "$FROM" --mapper fixedpoint --shade "$SHADE" --zoom "$ZOOM" \
            --size "${s}x${s}" --frames "$FRAMES" --threads "$THREADS" --sample 0.5 --quiet > "$log" 2>&1 || true
        v=$(grep -o 'median_ms=[0-9.]*' "$log" | tail -1 | cut -d= -f2); v=${v:-NA}
        vc=$(grep -o 'mean_ms=[0-9.]* .*cpu_util=[0-9.]*' "$log" | tail -1 |
             awk '{for (i = 1; i <= NF; i++) {split($i, kv, "="); m[kv[1]] = kv[2]} printf "%.1f", m["mean_ms"] * m["cpu_util"]}')
        vc=${vc:-NA}
      fi
      echo "vol=$n size=$s rep=$rep ll_ms=$l ll_cpu_ms=$lc ll_bytes=$mb vtk_ms=$v vtk_cpu_ms=$vc" | tee -a "$OUT/runs.txt"
    done
  done
  rm -f "$vol"
done
fi
ours_isa=$(cat "$OUT"/ll_*.json 2>/dev/null | grep -o '"isa":"[^"]*"' | sort -u | cut -d'"' -f4 | paste -sd/ -)

field() { grep "vol=$1 size=$2 " "$OUT/runs.txt" | grep -o "$3=[0-9.e+-]*" | cut -d= -f2 | median_of || true; }
{
  echo "Frame time (median ms of $FRAMES frames of a turntable after $WARMUP warm-up) on $CPU_MODEL, $THREADS threads;"
  echo "ours with ISA ${ours_isa:-?}$([ -n "$ISA" ] && echo " (LAYERLENS_ISA=$ISA)"), Phong $SHADE, step 0.5 voxel, the shared CT resampled to N^3;"
  echo "each cell: LayerLens ms / VTK fixed-point ms (VTK / LayerLens by median; by CPU ms per frame)."
  echo
  printf "| volume | MB held |"; for s in $SIZES; do printf " %s^2 |" "$s"; done; echo
  printf "|---|---|"; for s in $SIZES; do printf -- "---|"; done; echo
  for n in $VOLS; do
    grep -q "vol=$n " "$OUT/runs.txt" || continue   # not run (a run stopped part way)
    mb=$(field "$n" "$(echo $SIZES | cut -d' ' -f1)" ll_bytes)
    printf "| %s^3 | %s |" "$n" "$(awk -v b="${mb:-0}" 'BEGIN{printf "%.0f", b / 1048576}')"
    for s in $SIZES; do
      l=$(field "$n" "$s" ll_ms); v=$(field "$n" "$s" vtk_ms)
      if [ -z "$l" ]; then printf " - |"; continue; fi
      lc=$(field "$n" "$s" ll_cpu_ms); vc=$(field "$n" "$s" vtk_cpu_ms)
      if [ -n "$v" ]; then
        r=$(awk -v a="$v" -v b="$l" 'BEGIN{printf "%.1fx", a/b}')
        rc=$( [ -n "$vc" ] && [ -n "$lc" ] && awk -v a="$vc" -v b="$lc" 'BEGIN{printf "%.1fx", a/b}' || echo "-")
        printf " %.0f / %.0f (%s; %s) |" "$l" "$v" "$r" "$rc"
      else
        printf " %.0f |" "$l"
      fi
    done
    echo
  done
  echo
  echo "(\"MB held\": \`renderer_bytes\` of \`bench --json\` at the smallest image: volume, gradients, bricks, tables.)"
} | tee "$OUT/table.md"
