#!/usr/bin/env bash
# Transect runs side by side in one process (app/batch/transect_batch.hpp): `runout map` on a
# scenario with two DEM transects and a two-member ensemble (four transect runs), once one
# run at a time on one thread and once with `--jobs 2` (two runs at once, a thread each),
# gives byte-identical rasters, envelopes and map.json: a transect's numbers depend only on
# its inputs (not on its thread count, nor on what runs beside it), so any difference is a
# bug (a race between the runs). Also checks that two runs did overlap (a second run started
# before the first one ended), that auto (the default on 2 threads) runs two at once too, and
# that a bad --jobs is refused.
# Usage: map_jobs.sh RUNOUT SCENARIO OUTDIR
set -uo pipefail
runout=$1 scenario=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
# shellcheck source=map_compare.sh
source "$(dirname "$0")/map_compare.sh"

"$runout" map "$scenario" --out "$out/serial" --threads 1 > "$out/serial.log" 2>&1 \
  || { cat "$out/serial.log" >&2; fail "runout map --threads 1 failed"; }
"$runout" map "$scenario" --out "$out/jobs" --threads 2 --jobs 2 > "$out/jobs.log" 2>&1 \
  || { cat "$out/jobs.log" >&2; fail "runout map --jobs 2 failed"; }
grep -q '^2 transect runs at once, 1 thread each$' "$out/jobs.log" \
  || { cat "$out/jobs.log" >&2; fail "no line saying that 2 runs go at once"; }
grep -q 'runs at once' "$out/serial.log" && fail "the 1-thread run says it ran several at once"
# Overlap: when the first run ended (its "N particles, ..." line), a second had started.
started_before_first_end=$(awk '/running it$/ { n++ } / particles, / { print n; exit }' "$out/jobs.log")
[[ ${started_before_first_end:-0} -ge 2 ]] \
  || { cat "$out/jobs.log" >&2; fail "the runs did not overlap ($started_before_first_end started before the first ended)"; }

same_maps "$out/serial" "$out/jobs" "--jobs 2 run"
n=$compared

# Auto: on 2 threads, two at once as well; the same maps.
"$runout" map "$scenario" --out "$out/auto" --threads 2 > "$out/auto.log" 2>&1 \
  || { cat "$out/auto.log" >&2; fail "runout map --threads 2 failed"; }
grep -q '^2 transect runs at once, 1 thread each$' "$out/auto.log" || fail "auto did not run 2 at once on 2 threads"
same_maps "$out/serial" "$out/auto" "run with the default --jobs on 2 threads"

# A bad --jobs value is refused by name.
if "$runout" map "$scenario" --out "$out/bad" --jobs -1 > "$out/bad.log" 2>&1; then fail "--jobs -1 accepted"; fi
grep -q -- '--jobs' "$out/bad.log" || { cat "$out/bad.log" >&2; fail "the message does not name --jobs"; }
[[ ! -e $out/bad ]] || fail "$out/bad was written for a bad --jobs"
echo "map with 2 runs at once: $n files identical to one run at a time"
