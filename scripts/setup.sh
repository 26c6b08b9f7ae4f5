#!/usr/bin/env bash
# LayerLens setup for Debian 12 (bookworm). Idempotent; run as root.
# Installs every Debian package the build, the tests and the demo need,
# plus the sample scans (mricron-data: Colin27 T1; invesalius-examples: a head CT).
set -euo pipefail
if [ "$(id -u)" -ne 0 ]; then
  echo "setup.sh: must run as root (apt-get)" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
PKGS=(
  build-essential cmake ninja-build pkg-config git
  help2man dpkg-dev
  clang clang-format libclang-rt-14-dev
  libinsighttoolkit5-dev
  nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libpng-dev zlib1g-dev libarchive-dev
  libnifti2-dev
  libtbb-dev libxsimd-dev
  libboost-dev
  libglfw3-dev libimgui-dev libepoxy-dev
  libavcodec-dev libavformat-dev libswscale-dev libavutil-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth libgl1-mesa-dri mesa-utils
  pybind11-dev python3-dev python3-setuptools python3-wheel python3-pip python3-pytest
  python3-numpy python3-nibabel python3-pydicom python3-pil
  mricron-data invesalius-examples
  snakemake slurm-wlm munge
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup.sh: installing ${missing[*]}" >&2
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup.sh: all packages present" >&2
fi
