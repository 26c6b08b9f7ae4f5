#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, docs/fuzzing.md) with clang (ASan+UBSan, coverage on all
# of our code) into their own build folder and runs each for SECONDS (default 30) from its seed
# corpus: seeds made now from $LAYERLENS_DATA (downsampled scans, cut recordings: never stored
# in the repository), the small hand-made ones in fuzz/corpus/<target>/, and what earlier runs
# found ($build/fuzz-corpus/<target>, kept between runs).
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]    (default: every target, one after the other)
#   build folder: $LAYERLENS_FUZZ_BUILD or build-fuzz; figures of each run: $LAYERLENS_FUZZ_STATS or $build/fuzz-stats.tsv
#   extra libFuzzer flags: $LAYERLENS_FUZZ_FLAGS (e.g. "-runs=1000000")
# Exits 1 when a target finds a crash (the input is in $build/fuzz-artifacts/).
set -euo pipefail
secs="${1:-30}"
shift || true
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LAYERLENS_FUZZ_BUILD:-$root/build-fuzz}"
jobs="${LAYERLENS_JOBS:-2}"
data="${LAYERLENS_DATA:-$root/../shared/data}"
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
# -O1 with line tables: the ITK-heavy files of ll::io and ll::mri compile in a fraction of -O2 -g's time.
san="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" "${launcher[@]}" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_FLAGS="$san" -DCMAKE_CXX_FLAGS="$san -include $root/fuzz/itk_clang_compat.h" \
  -DLAYERLENS_FUZZ=ON -DLAYERLENS_TESTS=OFF -DLAYERLENS_BENCH=OFF -DLAYERLENS_VIEWER=OFF -DLAYERLENS_CUDA=OFF \
  -DLAYERLENS_PYTHON=OFF >/dev/null
if [ $# -gt 0 ]; then
  targets=("$@")
else
  targets=()
  for f in "$root"/fuzz/fuzz_*.cpp; do targets+=("$(basename "$f" .cpp)"); done
fi
cmake --build "$build" -j "$jobs" --target make_seeds "${targets[@]}"

# Scratch on tmpfs where there is one: the file-based targets write every input to a file.
tmp="$(mktemp -d "$( [ -d /dev/shm ] && echo /dev/shm || echo "${TMPDIR:-/tmp}")/layerlens-fuzz-XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
seeds="$tmp/seeds"
mkdir -p "$seeds" "$build/fuzz-artifacts"
# The seed maker must not trip the sanitizers' leak check on ITK's singletons.
ASAN_OPTIONS=detect_leaks=0 "$build/fuzz/make_seeds" "$seeds" "$data"
mkdir -p "$seeds/fuzz_dicom" "$seeds/fuzz_tf_json"
# The pydicom slices (explicit and implicit VR, big endian) and one slice of a real CT series, their
# pixel data cropped to 8 x 8 by pydicom (fuzz/shrink_dicom.py: the headers are what the DICOM
# path parses; kB-sized inputs keep fuzz_dicom fast).
first_ct="$(ls "$data"/dicom/ct_head_ge_gantry_tilt/*.dcm 2>/dev/null | head -1 || true)"
dicoms=("$data"/dicom/pydicom_single_slices/*.dcm ${first_ct:+"$first_ct"})
[ -f "${dicoms[0]}" ] && /usr/bin/python3 "$root/fuzz/shrink_dicom.py" "$seeds/fuzz_dicom" "${dicoms[@]}"
cp "$root"/presets/*.json "$seeds/fuzz_tf_json/"
mkdir -p "$seeds/fuzz_raw_sidecar" "$seeds/fuzz_inv3"
printf '%s' '{"dims": [64, 64, 93], "type": "int16", "endianness": "little", "spacing": [3.2, 3.2, 1.5]}' \
  >"$seeds/fuzz_raw_sidecar/a.json"
printf '%s' '{"dims": [2, 2, 2], "type": "float64", "endianness": "big", "header_bytes": 4, "rescale": {"slope": 2, "intercept": -1},
 "affine": [[-1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]], "data_file": "x.raw"}' >"$seeds/fuzz_raw_sidecar/b.json"
mkdir -p "$tmp/p"
cat >"$tmp/p/main.plist" <<'PLIST'
<?xml version="1.0" encoding="UTF-8"?>
<plist version="1.0"><dict><key>matrix</key><dict><key>dtype</key><string>int16</string>
<key>filename</key><string>matrix.dat</string><key>shape</key><array><integer>2</integer><integer>2</integer>
<integer>2</integer></array></dict><key>spacing</key><array><real>1.0</real><real>1.0</real><real>2.5</real></array>
<key>modality</key><string>CT</string><key>flag</key><true/></dict></plist>
PLIST
head -c 16 /dev/zero >"$tmp/p/matrix.dat"
tar -C "$tmp" -czf "$seeds/fuzz_inv3/small.inv3" p
cp "$tmp/p/main.plist" "$seeds/fuzz_inv3/main.plist"

stats="${LAYERLENS_FUZZ_STATS:-$build/fuzz-stats.tsv}"
printf 'target\tseconds\texecutions\texec_per_s\tcov\tft\tcorpus\tfindings\n' >"$stats"
found=0
for t in "${targets[@]}"; do
  echo "== fuzzing $t for ${secs}s"
  corpus="$build/fuzz-corpus/$t"
  mkdir -p "$corpus" "$seeds/$t"
  dirs=("$corpus" "$seeds/$t")
  [ -d "$root/fuzz/corpus/$t" ] && dirs+=("$root/fuzz/corpus/$t")
  log="$build/fuzz-$t.log"
  # libFuzzer exits non-zero on a finding; the artifacts below are the verdict.
  # shellcheck disable=SC2086
  # Leaks inside Debian's libraries (MetaIO leaves a buffer behind on a malformed .mha) are theirs:
  # the suppressions of the ASan test build.
  # The longest input: what the format's interesting part needs (headers and a few voxels, a few
  # frames, a small archive). Longer inputs only make each execution slower.
  case "$t" in
    fuzz_dicom | fuzz_recording) max_len=8192 ;;
    fuzz_nifti | fuzz_nrrd | fuzz_metaimage) max_len=4096 ;;
    fuzz_inv3) max_len=65536 ;;
    *) max_len=16384 ;;  # the other JSON readers
  esac
  # ITK's NrrdIO leaks on most malformed headers (suppressed, scripts/lsan.supp), and libFuzzer's
  # leak check after each such input scans the whole heap: 80% of the target's time. Its leaks
  # are checked once, at the end of the run, instead (a report there is a finding, below).
  leak_flag=()
  [ "$t" = fuzz_nrrd ] && leak_flag=(-detect_leaks=0)
  LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0" TMPDIR="$tmp" "$build/fuzz/$t" -max_total_time="$secs" -rss_limit_mb=1024 -max_len="$max_len" -timeout=25 "${leak_flag[@]}" \
    -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/$t-" ${LAYERLENS_FUZZ_FLAGS:-} "${dirs[@]}" \
    >"$log" 2>&1 || true
  grep -E "^(#[0-9]+.*DONE|Done|==.*ERROR|SUMMARY)" "$log" || true
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)"
  last="$(grep -E '^#[0-9]+' "$log" | tail -1)"
  cov="$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")"
  ft="$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")"
  corp="$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<<"$last")"
  # slow-unit-* files are libFuzzer's notes of inputs over 10 s (a busy machine makes them), not
  # failures; a timeout (-timeout=25) is.
  n="$(find "$build/fuzz-artifacts" -name "$t-*" ! -name "$t-slow-unit-*" | wc -l)"
  # A leak found by the check at the end of the run leaves no artifact, only its report.
  if grep -q "ERROR: LeakSanitizer" "$log"; then n=$((n + 1)); fi
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$t" "$secs" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$n" >>"$stats"
  if [ "$n" -gt 0 ]; then
    echo "fuzz.sh: $t found a crash: $(find "$build/fuzz-artifacts" -name "$t-*" ! -name "$t-slow-unit-*")" >&2
    grep -E "^==[0-9]+==.*ERROR|^SUMMARY|Assertion" "$log" | head -3 >&2 || true
    found=1
  fi
done
column -t -s $'\t' "$stats"
[ "$found" -eq 0 ] && echo "fuzz.sh: no findings"
exit "$found"
