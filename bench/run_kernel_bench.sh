#!/usr/bin/env bash
# `make bench`: the side-by-side kernel benchmark against LAMMPS (bench/RESULTS.md).
set -euo pipefail
cd "$(dirname "$0")/.."
python3 bench/kernel_vs_lammps.py "$@"
