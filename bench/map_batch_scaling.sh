#!/usr/bin/env bash
# Batch scaling of `runout map` (issue 6): the same map batch run serially with 1 thread,
# serially with OpenMP threads inside each transect, RANKS transect runs at once in one
# process with 1 thread each (`--jobs`, app/batch/transect_batch.hpp), and over MPI ranks
# with 1 thread each (transects spread over ranks, app/batch/ranks.hpp). Each configuration runs REPEATS times
# into a fresh folder (nothing reused); the median wall time and its ratio to the 1-thread
# serial run are printed as a Markdown table for bench/RESULTS.md, and the maps of every
# configuration are compared byte for byte with the first (same thread count => same maps).
# Usage: bench/map_batch_scaling.sh [SCENARIO] [RANKS] [REPEATS]
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-scenarios/malin-site.toml}
ranks=${2:-2}
repeats=${3:-3}
runout=build/bin/runout
out=$(mktemp -d /tmp/runout-map-bench.XXXXXX)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

wall() {  # wall seconds of one command
  local t0 t1
  t0=$(date +%s.%N)
  "$@" > /dev/null 2>&1 || { echo "failed: $*" >&2; exit 1; }
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }'
}
median() { printf '%s\n' "$@" | sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

declare -A times
configs=("serial, 1 thread" "serial, $ranks OpenMP threads" "$ranks runs at once (--jobs $ranks), 1 thread each"
         "mpirun -np $ranks, 1 thread per rank")
for r in $(seq "$repeats"); do
  times[0]+=" $(wall "$runout" map "$scenario" --out "$out/s1-$r" --threads 1 --quiet)"
  times[1]+=" $(wall "$runout" map "$scenario" --out "$out/sT-$r" --threads "$ranks" --jobs 1 --quiet)"
  times[2]+=" $(wall "$runout" map "$scenario" --out "$out/jobs-$r" --threads "$ranks" --jobs "$ranks" --quiet)"
  times[3]+=" $(wall mpirun --oversubscribe -np "$ranks" "$runout" map "$scenario" --out "$out/mpi-$r" --threads 1 --quiet)"
done
jobs=$(find "$out/s1-1" -name transect.json | wc -l)
same=yes
for f in "$out"/s1-1/*.tif; do
  for c in sT-1 jobs-1 mpi-1; do cmp -s "$f" "$out/$c/$(basename "$f")" || same=no; done
done
base=$(median ${times[0]})
echo "$(date -u +%F), $(nproc) cores, $scenario: $jobs transect runs; $repeats repeats each"
echo
echo "| configuration | wall [s] (runs) | median [s] | speed-up |"
echo "|---|---|---:|---:|"
for k in 0 1 2 3; do
  m=$(median ${times[$k]})
  runs=$(printf '%.1f, ' ${times[$k]}); runs=${runs%, }
  printf '| %s | %s | %.1f | %.2f |\n' "${configs[$k]}" "$runs" "$m" "$(awk -v a="$base" -v b="$m" 'BEGIN { print a / b }')"
done
echo
echo "rasters of every configuration byte-identical to the serial 1-thread run: $same"
rm -rf "$out"
