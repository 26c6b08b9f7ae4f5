#!/usr/bin/env bash
# Debian packages from CPack: layerlens_<version>_<arch>.deb (the command, the viewer where it
# was built, presets, man page) and layerlens-dev_<version>_<arch>.deb (headers, static
# libraries, the CMake package), written to build/ (or $LAYERLENS_BUILD).
#
#   bash scripts/package.sh           package the existing build (building it first if there is none)
#   bash scripts/package.sh --check   also, as root: install layerlens_*.deb with apt-get, render the
#                                     shared head CT with the installed /usr/bin/layerlens from /tmp,
#                                     check the PNG, and remove the package again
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
if dpkg-query -W -f='${Status}' layerlens 2>/dev/null | grep -q "install ok installed"; then
  echo "package.sh --check: a layerlens package is already installed; not touching it" >&2
  exit 1
fi
deb="$(ls "$build"/layerlens_*.deb)"
export DEBIAN_FRONTEND=noninteractive
trap 'apt-get remove -y -qq layerlens >/dev/null 2>&1 || dpkg -r layerlens >/dev/null 2>&1 || true' EXIT
apt-get install -y -qq --no-install-recommends "$deb" >/dev/null
out="$(mktemp -d /tmp/layerlens-deb.XXXXXX)"
(
  cd /tmp
  [ "$(command -v layerlens)" = /usr/bin/layerlens ] || { echo "package.sh --check: layerlens is $(command -v layerlens), not /usr/bin/layerlens" >&2; exit 1; }
  layerlens --version
  layerlens render "$ct" -o "$out/x.png" --tf ct-head
)
magic="$(head -c 8 "$out/x.png" | od -An -tx1 | tr -d ' \n')"
size="$(stat -c %s "$out/x.png")"
[ "$magic" = 89504e470d0a1a0a ] || { echo "package.sh --check: $out/x.png is not a PNG" >&2; exit 1; }
[ "$size" -gt 10000 ] || { echo "package.sh --check: $out/x.png is only $size bytes" >&2; exit 1; }
man -w layerlens >/dev/null 2>&1 || [ -f /usr/share/man/man1/layerlens.1 ] || { echo "package.sh --check: no man page installed" >&2; exit 1; }
rm -rf "$out"
apt-get remove -y -qq layerlens >/dev/null
trap - EXIT
[ ! -e /usr/bin/layerlens ] || { echo "package.sh --check: /usr/bin/layerlens is still there after removal" >&2; exit 1; }
echo "package.sh --check: $(basename "$deb") installed, rendered a ${size}-byte PNG from /tmp, removed"
