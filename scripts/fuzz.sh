#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan+UBSan+coverage on all of ll::io) into their own
# build folder and runs each for $1 seconds (default 30) from a small seed corpus.
# Usage: scripts/fuzz.sh [SECONDS]      (build folder: $LAYERLENS_FUZZ_BUILD or build-fuzz)
set -euo pipefail
secs="${1:-30}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LAYERLENS_FUZZ_BUILD:-$root/build-fuzz}"
jobs="${LAYERLENS_JOBS:-2}"
san="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_FLAGS="$san" -DCMAKE_CXX_FLAGS="$san" \
  -DLAYERLENS_FUZZ=ON -DLAYERLENS_TESTS=OFF -DLAYERLENS_BENCH=OFF -DLAYERLENS_VIEWER=OFF -DLAYERLENS_CUDA=OFF >/dev/null
targets=(fuzz_raw_sidecar fuzz_inv3)
cmake --build "$build" -j "$jobs" --target "${targets[@]}"

# Seed corpora (regenerated each run; findings go to $build/fuzz-artifacts).
seeds="$build/fuzz-seeds"
rm -rf "$seeds" && mkdir -p "$seeds/fuzz_raw_sidecar" "$seeds/fuzz_inv3" "$build/fuzz-artifacts"
printf '%s' '{"dims": [64, 64, 93], "type": "int16", "endianness": "little", "spacing": [3.2, 3.2, 1.5]}' \
  >"$seeds/fuzz_raw_sidecar/a.json"
printf '%s' '{"dims": [2, 2, 2], "type": "float64", "endianness": "big", "header_bytes": 4, "rescale": {"slope": 2, "intercept": -1},
 "affine": [[-1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]], "data_file": "x.raw"}' >"$seeds/fuzz_raw_sidecar/b.json"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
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

for t in "${targets[@]}"; do
  echo "== fuzzing $t for ${secs}s"
  "$build/fuzz/$t" -max_total_time="$secs" -rss_limit_mb=1024 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$build/fuzz-artifacts/$t-" "$seeds/$t" 2>&1 | grep -E "^(#[0-9]+.*DONE|Done|stat::number_of_executed_units|==.*ERROR|SUMMARY)" || true
  # libFuzzer exits non-zero on a finding; the grep above hides the code, so check artifacts.
  if ls "$build/fuzz-artifacts/$t-"* >/dev/null 2>&1; then
    echo "fuzz.sh: $t found a crash: $(ls "$build/fuzz-artifacts/$t-"*)" >&2
    exit 1
  fi
done
echo "fuzz.sh: no findings"
