#!/usr/bin/env bash
# Build + settle the LAMMPS reference slabs (untimed set-up) for the side-by-side benchmark.
# Usage: bench/lammps/prep.sh OUTDIR N...     N in {5000, 20000, 80000}
# Writes OUTDIR/block_N.data (skipped if it already exists) and OUTDIR/prep_N.log.
# Decks are taken from $LAMMPS_DECKS (default: <repo>/../shared/bench/lammps).
# Runs LAMMPS on 1 rank; set LMP to use another binary (default: lmp on PATH).
set -euo pipefail

usage() { echo "usage: $0 OUTDIR N...   (N in 5000 20000 80000)" >&2; exit 2; }
[[ $# -ge 2 ]] || usage

LMP=${LMP:-lmp}
if ! command -v "$LMP" >/dev/null 2>&1; then
    echo "error: LAMMPS executable '$LMP' not found on PATH (install the Debian 'lammps' package or set LMP=...)" >&2
    exit 1
fi

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [[ -z "${LAMMPS_DECKS:-}" ]]; then
    top=$(git -C "$script_dir" rev-parse --show-toplevel 2>/dev/null) || {
        echo "error: not inside a git checkout; set LAMMPS_DECKS to the directory holding in.prep" >&2
        exit 1
    }
    LAMMPS_DECKS="$top/../shared/bench/lammps"
fi
if [[ ! -f "$LAMMPS_DECKS/in.prep" ]]; then
    echo "error: $LAMMPS_DECKS/in.prep not found (set LAMMPS_DECKS)" >&2
    exit 1
fi

outdir=$1; shift
# validate all sizes before doing any work
for n in "$@"; do
    case "$n" in
        5000|20000|80000) ;;
        *) echo "error: unsupported N '$n' (expected 5000, 20000 or 80000)" >&2; exit 2 ;;
    esac
done

mkdir -p "$outdir"
cp -f "$LAMMPS_DECKS/in.prep" "$outdir/in.prep"

for n in "$@"; do
    case "$n" in
        5000)  nx=100 ;;
        20000) nx=400 ;;
        80000) nx=1600 ;;
    esac
    if [[ -f "$outdir/block_$n.data" ]]; then
        echo "prep: $outdir/block_$n.data exists, skipping N=$n"
        continue
    fi
    echo "prep: N=$n (nx=$nx ny=25) -> $outdir/block_$n.data"
    start=$(date +%s)
    if ! (cd "$outdir" && "$LMP" -in in.prep -var nx "$nx" -var ny 25 -log "prep_$n.log"); then
        echo "error: LAMMPS failed for N=$n; see $outdir/prep_$n.log" >&2
        exit 1
    fi
    if [[ ! -f "$outdir/block_$n.data" ]]; then
        echo "error: LAMMPS finished but $outdir/block_$n.data was not written; see $outdir/prep_$n.log" >&2
        exit 1
    fi
    echo "prep: N=$n done in $(( $(date +%s) - start )) s"
done
