#!/usr/bin/env bash
# Debian packages from CPack: layerlens_<version>_<arch>.deb (the command, the viewer where it
# was built, presets, man page) and layerlens-dev_<version>_<arch>.deb (headers, static
# libraries, the CMake package), written to build/ (or $LAYERLENS_BUILD).
#
#   bash scripts/package.sh           package the existing build (building it first if there is none)
#   bash scripts/package.sh --check   also, as root: install layerlens_*.deb with apt-get, render the
#                                     shared head CT with the installed /usr/bin/layerlens from /tmp
#                                     and check the PNG; then install layerlens-dev_*.deb, build
#                                     examples/consumer against it (find_package from /usr) and run
#                                     it; remove both packages again
#
# Reuses the Release build in build/ (CI's test step made it); cpack only installs and archives.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LAYERLENS_BUILD:-$root/build}"
check=0
for a in "$@"; do
  case "$a" in
    --check) check=1 ;;
    *) echo "package.sh: unknown argument '$a' (expected --check)" >&2; exit 2 ;;
  esac
done
command -v dpkg-shlibdeps >/dev/null 2>&1 || {
  echo "package.sh: dpkg-shlibdeps is missing (Debian package dpkg-dev; scripts/setup.sh installs it)" >&2
  exit 2
}
if [ ! -f "$build/CPackConfig.cmake" ]; then
  bash "$root/scripts/build.sh" -DLAYERLENS_WERROR=ON
fi
cd "$build"
rm -f layerlens_*.deb layerlens-dev_*.deb
# cpack first brings the build up to date (nothing to do after a build), then installs each
# component into _CPack_Packages and runs dpkg-shlibdeps for the runtime package's Depends.
cpack -G DEB >cpack.log 2>&1 || { cat cpack.log >&2; exit 1; }
shopt -s nullglob
debs=(layerlens_*.deb layerlens-dev_*.deb)
[ ${#debs[@]} -eq 2 ] || { cat cpack.log >&2; echo "package.sh: expected two .deb files, got: ${debs[*]}" >&2; exit 1; }
for d in "${debs[@]}"; do
  echo "package.sh: $build/$d ($(du -k "$d" | cut -f1) KiB)"
  dpkg-deb --field "$d" Package Version Architecture Section Depends | sed 's/^/  /'
done
[ "$check" -eq 1 ] || exit 0

# The install check: a clean install of the runtime package, run from another folder.
if [ "$(id -u)" -ne 0 ]; then
  echo "package.sh --check: must run as root (apt-get install)" >&2
  exit 1
fi
data="${LAYERLENS_DATA:-$root/../shared/data}"
ct="$data/ct/invesalius_cranium0051_head_ct_hu.nii.gz"
[ -f "$ct" ] || { echo "package.sh --check: missing the shared head CT $ct (set LAYERLENS_DATA)" >&2; exit 2; }
ct="$(realpath "$ct")"  # the checks run from /tmp
for p in layerlens layerlens-dev; do
  if dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    echo "package.sh --check: the package $p is already installed; not touching it" >&2
    exit 1
  fi
done
deb="$(ls "$build"/layerlens_*.deb)"
devdeb="$(ls "$build"/layerlens-dev_*.deb)"
export DEBIAN_FRONTEND=noninteractive
out="$(mktemp -d /tmp/layerlens-deb.XXXXXX)"
cleanup() {
  apt-get remove -y -qq layerlens-dev layerlens >/dev/null 2>&1 || dpkg -r layerlens-dev layerlens >/dev/null 2>&1 || true
  rm -rf "$out"
}
trap cleanup EXIT
fail() { echo "package.sh --check: $*" >&2; exit 1; }
check_png() {
  local magic size
  magic="$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')"
  size="$(stat -c %s "$1")"
  [ "$magic" = 89504e470d0a1a0a ] || fail "$1 is not a PNG"
  [ "$size" -gt 10000 ] || fail "$1 is only $size bytes"
  echo "$size"
}

# 1. The runtime package alone: /usr/bin/layerlens renders the CT from another folder.
apt-get install -y -qq --no-install-recommends "$deb" >/dev/null
(
  cd /tmp
  [ "$(command -v layerlens)" = /usr/bin/layerlens ] || fail "layerlens is $(command -v layerlens), not /usr/bin/layerlens"
  layerlens --version
  layerlens render "$ct" -o "$out/x.png" --tf ct-head
)
size="$(check_png "$out/x.png")"
zcat /usr/share/man/man1/layerlens.1.gz 2>/dev/null | grep -q '^\.TH LAYERLENS' || fail "no man page /usr/share/man/man1/layerlens.1.gz"
echo "package.sh --check: $(basename "$deb"): /usr/bin/layerlens rendered a ${size}-byte PNG from /tmp"

# 2. The dev package: the consumer finds the package in /usr (no CMAKE_PREFIX_PATH).
apt-get install -y -qq --no-install-recommends "$devdeb" >/dev/null
cmake -S "$root/examples/consumer" -B "$out/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release >"$out/consumer.log" 2>&1 \
  || { cat "$out/consumer.log" >&2; fail "configuring examples/consumer against /usr failed"; }
cmake --build "$out/consumer" >>"$out/consumer.log" 2>&1 || { cat "$out/consumer.log" >&2; fail "building examples/consumer failed"; }
(cd /tmp && LAYERLENS_PRESETS=/usr/share/layerlens/presets "$out/consumer/render_png" "$ct" ct-head "$out/consumer.png")
size="$(check_png "$out/consumer.png")"
echo "package.sh --check: $(basename "$devdeb"): examples/consumer built against /usr rendered a ${size}-byte PNG"

apt-get remove -y -qq layerlens-dev layerlens >/dev/null
[ ! -e /usr/bin/layerlens ] || fail "/usr/bin/layerlens is still there after removal"
[ ! -e /usr/lib/cmake/LayerLens ] || fail "/usr/lib/cmake/LayerLens is still there after removal"
echo "package.sh --check: both packages installed, used and removed"
