#!/usr/bin/env bash
# Installs every Debian 12 package Hepatica needs to build, test and package.
# Idempotent: packages already present are skipped by apt-get.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config git file dpkg-dev
  qt6-base-dev libqt6opengl6-dev libqt6svg6 libgl-dev libglx-dev
  libvtk9-dev
  libinsighttoolkit5-dev libgdcm-tools
  libopencv-dev
  libeigen3-dev libsuitesparse-dev libceres-dev
  libopenblas0-pthread  # the BLAS CHOLMOD calls (see select_blas)
  libcgal-dev libgmp-dev libmpfr-dev
  libmaxflow-dev
  nlohmann-json3-dev libcli11-dev zlib1g-dev libzip-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth libgl1-mesa-dri mesa-utils
  clang-14 libclang-rt-14-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

# CHOLMOD's supernodal factorisation (spherical maps) runs 1.2-1.4x faster
# on OpenBLAS than on ATLAS (docs/mapping.md, "Session 5"). The pthread
# build, because it may be called from several threads at once (the serial
# build corrupts concurrent calls); libhepatica-core sets it to one thread
# when it loads (mapping/SerialOpenMP.cpp). Selected explicitly, all three
# links: another BLAS may win the alternatives' auto mode, and the libblas.so.3
# of each flavour loads whichever libopenblas.so.0 the system link names.
select_blas() {
  local dir=/usr/lib/x86_64-linux-gnu/openblas-pthread
  $SUDO update-alternatives --quiet --set libblas.so.3-x86_64-linux-gnu "$dir/libblas.so.3"
  $SUDO update-alternatives --quiet --set liblapack.so.3-x86_64-linux-gnu "$dir/liblapack.so.3"
  $SUDO update-alternatives --quiet --set libopenblas.so.0-x86_64-linux-gnu "$dir/libopenblas.so.0"
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  select_blas
  exit 0
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
select_blas
