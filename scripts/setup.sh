#!/usr/bin/env bash
# Installs every Debian package that runout's build, tests and demo need.
# Idempotent: packages already installed are skipped, and apt is not touched
# when nothing is missing. Run as root on Debian 12 (bookworm).
#   scripts/setup.sh           build + test + demo dependencies
#   scripts/setup.sh --bench   also the peer code for bench/ (LAMMPS)
#   scripts/setup.sh --fuzz    also clang + libFuzzer + clang's OpenMP for tests/fuzz/
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libcgal-dev libgdal-dev gdal-bin libhdf5-dev
  libtomlplusplus-dev libcli11-dev libfmt-dev libspdlog-dev libcairo2-dev
  libpng-dev zlib1g-dev  # figures: PNG written with libpng at a fast zlib level (app/io/png_file.hpp)
  nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libssl-dev  # maps: SHA-256 of the scenario file in raster metadata (OpenSSL libcrypto)
  libopenmpi-dev openmpi-bin  # `mpirun -np N runout map`: transect batches over ranks
)
if [[ "${1:-}" == "--bench" ]]; then
  packages+=(lammps python3)
fi
if [[ "${1:-}" == "--fuzz" ]]; then
  packages+=(clang libclang-rt-14-dev libomp-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  echo "setup: need root to install packages (run as root, or install: ${missing[*]})" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
