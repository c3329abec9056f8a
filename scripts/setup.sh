#!/usr/bin/env bash
# Installs flexmem's Debian packages (only those missing) and builds it.
# Idempotent; run as root on Debian 12.
#   FLEXMEM_BUILD_DIR   build folder (default: build)
#   FLEXMEM_CMAKE_ARGS  extra CMake arguments (e.g. -DFLEXMEM_SANITIZE=ON)
#   CI=true             warnings become errors
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config libeigen3-dev libsuitesparse-dev libgmsh-dev gmsh libhdf5-dev
          catch2 libtomlplusplus-dev libcli11-dev voro++-dev python3-h5py python3-matplotlib python3-numpy
          python3-dev pybind11-dev python3-pybind11 python3-pytest snakemake)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y --no-install-recommends "${missing[@]}"
fi

build_dir=${FLEXMEM_BUILD_DIR:-build}
cmake_args=(-DCMAKE_BUILD_TYPE=Release)
[ "${CI:-}" = "true" ] && cmake_args+=(-DFLEXMEM_WERROR=ON)
# shellcheck disable=SC2206
[ -n "${FLEXMEM_CMAKE_ARGS:-}" ] && cmake_args+=(${FLEXMEM_CMAKE_ARGS})
cmake -S . -B "$build_dir" "${cmake_args[@]}" > "$build_dir.configure.log" 2>&1 || { cat "$build_dir.configure.log"; exit 1; }
cmake --build "$build_dir" -j "$(nproc)"
