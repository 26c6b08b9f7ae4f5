#!/usr/bin/env bash
# GPU check (issue 9), for a machine with an NVIDIA GPU: builds the CUDA backend
# (-DLAYERLENS_CUDA=ON), runs its tests (CPU/CUDA parity), benchmarks `layerlens bench
# --backend cuda` at 512x512 and 1024x1024 on the shared CT (ct-head preset, Phong) and MRI
# (colin27, mri-t1 preset), with the CPU as the baseline on the same machine, and prints one
# Markdown table. Everything it produces goes under $OUT when set (the device tool's folder),
# else under $BUILD/gpu_check.
#
#   bash scripts/gpu_check.sh                   # full run (build + tests + bench)
#   SKIP_BUILD=1 bash scripts/gpu_check.sh      # reuse the build folder
#   FRAMES=96 CUDA_ARCHS="80-real;90" bash scripts/gpu_check.sh
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LAYERLENS_BUILD:-$root/build-gpu}"
data="${LAYERLENS_DATA:-$root/../shared/data}"
[ -d "$data" ] || data="$root/shared/data"
out="${OUT:-$build/gpu_check}"
frames="${FRAMES:-48}"
jobs="${LAYERLENS_JOBS:-$(nproc)}"
mkdir -p "$out"
log() { echo "== $*" | tee -a "$out/gpu_check.log"; }

ct="$data/ct/invesalius_cranium0051_head_ct_hu.nii.gz"
mri="$data/mri/colin27_ch2_t1_1mm_head_with_skull.nii.gz"

log "machine: $(uname -n), $(nproc) cores, $(date -u +%FT%TZ)"
if command -v nvidia-smi >/dev/null 2>&1; then
  nvidia-smi --query-gpu=name,driver_version,memory.total,clocks.max.sm,clocks.max.mem --format=csv \
    | tee "$out/gpu.csv" | tee -a "$out/gpu_check.log"
else
  log "nvidia-smi not found"
fi

if [ -z "${SKIP_BUILD:-}" ]; then
  log "configure + build (LAYERLENS_CUDA=ON) in $build"
  t0=$(date +%s)
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLAYERLENS_CUDA=ON -DLAYERLENS_VIEWER=OFF \
    -DLAYERLENS_BENCH=OFF ${CUDA_ARCHS:+-DCMAKE_CUDA_ARCHITECTURES=$CUDA_ARCHS} >"$out/configure.log" 2>&1 ||
    { tail -30 "$out/configure.log"; log "configure FAILED"; exit 1; }
  cmake --build "$build" -j "$jobs" --target layerlens test_cuda >"$out/build.log" 2>&1 ||
    { tail -40 "$out/build.log"; log "build FAILED"; exit 1; }
  log "build took $(($(date +%s) - t0)) s"
fi
exe="$build/bin/layerlens"
tests="$build/tests/cuda/test_cuda"

log "CUDA tests"
(cd "$build" && LAYERLENS_DATA="$data" LAYERLENS_BIN_DIR="$build" "$tests" --gtest_output="xml:$out/test_cuda.xml") \
  >"$out/test_cuda.log" 2>&1
test_rc=$?
grep -E "^\[(parity|cuda)\]|OK \]|FAILED|SKIPPED|PASSED" "$out/test_cuda.log" | tee -a "$out/gpu_check.log"
mkdir -p "$out/parity"
cp "$build"/tests/tmp/CudaParity.*/*.png "$out/parity/" 2>/dev/null || true

# One bench run -> one JSON line in $out/bench.jsonl.
bench() {  # name volume tf size backend extra...
  local name=$1 vol=$2 tf=$3 size=$4 backend=$5
  shift 5
  local f="$out/bench_${name}.json"
  if "$exe" bench "$vol" --tf "$tf" --shading on --size "$size" --frames "$frames" --warmup 3 --backend "$backend" \
    --json "$@" >"$f" 2>"$out/bench_${name}.err"; then
    tail -1 "$f" >>"$out/bench.jsonl"
  else
    log "bench $name FAILED: $(tail -2 "$out/bench_${name}.err")"
  fi
}
rm -f "$out/bench.jsonl"
log "bench ($frames frames each)"
for size in 512x512 1024x1024; do
  for g in onthefly precomputed; do
    bench "ct_${size}_${g}_linear" "$ct" ct-head "$size" cuda --gradients "$g" --cuda-volume linear
    bench "ct_${size}_${g}_texture" "$ct" ct-head "$size" cuda --gradients "$g" --cuda-volume texture
    bench "mri_${size}_${g}_linear" "$mri" mri-t1 "$size" cuda --gradients "$g" --cuda-volume linear
  done
  bench "mri_${size}_onthefly_texture" "$mri" mri-t1 "$size" cuda --gradients onthefly --cuda-volume texture
  # The CPU baseline on the same machine (fewer frames: it is slower).
  FRAMES_SAVE=$frames
  frames=8
  bench "ct_${size}_cpu" "$ct" ct-head "$size" cpu
  bench "mri_${size}_cpu" "$mri" mri-t1 "$size" cpu
  frames=$FRAMES_SAVE
done

# The table (plain bash: no python or jq needed on the GPU machine).
jget() { sed -n "s/.*\"$1\":\(\"[^\"]*\"\|[-0-9.eE+]*\).*/\1/p" <<<"$2" | tr -d '"'; }
table="$out/table.md"
{
  echo "GPU: $(tail -n +2 "$out/gpu.csv" 2>/dev/null | cut -d, -f1 | head -1); $frames timed frames (turntable), median; kernel time by CUDA events (upload and download excluded); 'frame' adds table upload + download."
  echo
  echo "| volume | size | backend | gradients | storage | median ms | fps | frame ms | M samples/frame | skipped |"
  echo "|---|---|---|---|---|---:|---:|---:|---:|---:|"
  while IFS= read -r j; do
    vol=$(basename "$(jget volume "$j")" | sed 's/\.nii\.gz$//')
    size=$(sed -n 's/.*"size":\[\([0-9]*\),\([0-9]*\)\].*/\1x\2/p' <<<"$j")
    be=$(jget backend "$j")
    st=$(jget cuda_volume "$j")
    printf "| %s | %s | %s | %s | %s | %.3f | %.0f | %s | %.2f | %.1f %% |\n" "$vol" "$size" "$be" "$(jget gradients "$j")" \
      "${st:--}" "$(jget median_ms "$j")" "$(jget fps "$j")" "$(jget frame_total_median_ms "$j" | sed 's/^$/-/')" \
      "$(awk "BEGIN{print $(jget samples_per_frame "$j")/1e6}")" "$(awk "BEGIN{print 100*$(jget skipped_share "$j")}")"
  done <"$out/bench.jsonl"
} >"$table"
echo
cat "$table" | tee -a "$out/gpu_check.log"
best=$(grep "invesalius.*| 512x512 | cuda" "$table" | awk -F'|' '{gsub(/ /,"",$8); print $8}' | sort -n | tail -1)
log "target: >= 2000 fps at 512x512 on the CT (ct-head, Phong); best CUDA variant: ${best:-none} fps"
log "CUDA tests exit code: $test_rc"
exit $test_rc
