#!/usr/bin/env bash
# `runout run` with several transects at once (app/batch/transect_batch.hpp): a scenario of
# two transects run one at a time on one thread, and two at once (`--jobs 2`, and the default
# on 2 threads), gives byte-identical results per transect (envelopes.csv, series.csv,
# run.h5, transect.json but for its wall times) and the same summary.json (but for wall
# times and how the runs were spread): a transect's numbers depend only on its inputs and
# its thread count, so any difference is a race between the runs. With two at once:
# --stop-after-steps stops both (exit 3, a checkpoint each) and --resume ends them with the
# numbers of the straight run; --resume then reuses both; a batch with failing transects
# still finishes the good one and reports the others.
# Usage: run_jobs.sh RUNOUT SCENARIO FAILING_SCENARIO OUTDIR
set -uo pipefail
runout=$1 scenario=$2 failing=$3 out=$4
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
ids=$(grep -o '^id = "[^"]*"' "$scenario" | cut -d'"' -f2)
[[ $(echo "$ids" | wc -l) -ge 2 ]] || fail "$scenario should have at least two transects"
same_runs() {  # $1, $2: output folders of two runs; $3: what the second is
  for id in $ids; do
    for f in envelopes.csv series.csv run.h5; do
      cmp -s "$1/$id/$f" "$2/$id/$f" || fail "$3: $id/$f differs from the run one at a time"
    done
    diff <(grep -v 'wall_s"\|"resumed"' "$1/$id/transect.json") \
         <(grep -v 'wall_s"\|"resumed"' "$2/$id/transect.json") > /dev/null \
      || fail "$3: $id/transect.json differs beyond its wall times"
  done
  diff <(grep -v 'wall_s"\|"resumed"\|"threads"\|"runs_at_once"' "$1/summary.json") \
       <(grep -v 'wall_s"\|"resumed"\|"threads"\|"runs_at_once"' "$2/summary.json") > /dev/null \
    || fail "$3: summary.json differs beyond wall times and how the runs were spread"
}

"$runout" run "$scenario" --out "$out/serial" --threads 1 > "$out/serial.log" 2>&1 \
  || { cat "$out/serial.log" >&2; fail "runout run --threads 1 failed"; }
grep -q '"runs_at_once": 1' "$out/serial/summary.json" || fail "summary.json of the 1-thread run: runs_at_once is not 1"
"$runout" run "$scenario" --out "$out/jobs" --threads 2 --jobs 2 > "$out/jobs.log" 2>&1 \
  || { cat "$out/jobs.log" >&2; fail "runout run --jobs 2 failed"; }
grep -q '^2 transect runs at once, 1 thread each$' "$out/jobs.log" \
  || { cat "$out/jobs.log" >&2; fail "no line saying that 2 runs go at once"; }
grep -q '"runs_at_once": 2' "$out/jobs/summary.json" || fail "summary.json does not say 2 runs went at once"
# Overlap: when the first run ended (its "N particles, ..." line), both had started packing.
started=$(awk '/: packing$/ { n++ } / particles, / { print n; exit }' "$out/jobs.log")
[[ ${started:-0} -ge 2 ]] || { cat "$out/jobs.log" >&2; fail "the runs did not overlap ($started started before the first ended)"; }
# The summary lists the transects in the scenario's order, whichever finished first.
[[ $(grep -o '"transect": "[^"]*"' "$out/jobs/summary.json" | cut -d'"' -f4) == "$ids" ]] \
  || fail "summary.json does not list the transects in the scenario's order"
same_runs "$out/serial" "$out/jobs" "--jobs 2"

"$runout" run "$scenario" --out "$out/auto" --threads 2 > "$out/auto.log" 2>&1 \
  || { cat "$out/auto.log" >&2; fail "runout run --threads 2 failed"; }
grep -q '^2 transect runs at once, 1 thread each$' "$out/auto.log" || fail "the default did not run 2 at once on 2 threads"
same_runs "$out/serial" "$out/auto" "the default --jobs on 2 threads"

# Stopped two at a time, then resumed two at a time: the straight run's numbers.
rc=0
"$runout" run "$scenario" --out "$out/stopped" --threads 2 --jobs 2 --quiet --stop-after-steps 2000 || rc=$?
[[ $rc -eq 3 ]] || fail "--stop-after-steps with --jobs 2 should exit 3 (incomplete), got $rc"
for id in $ids; do
  [[ -f $out/stopped/$id/checkpoint.h5 ]] || fail "no checkpoint of $id after --stop-after-steps"
done
[[ ! -e $out/stopped/summary.json ]] || fail "an incomplete batch wrote summary.json"
"$runout" run "$scenario" --out "$out/stopped" --threads 2 --jobs 2 --quiet --resume > /dev/null \
  || fail "--resume --jobs 2 failed"
grep -q '"resumed": true' "$out/stopped/$(echo "$ids" | head -1)/transect.json" || fail "the run did not resume from its checkpoint"
same_runs "$out/serial" "$out/stopped" "stopped and resumed two at a time"
"$runout" run "$scenario" --out "$out/stopped" --threads 2 --jobs 2 --resume > "$out/reuse.log" 2>&1 \
  || fail "a second --resume failed"
[[ $(grep -c 'finished earlier with the same inputs, reused' "$out/reuse.log") -eq $(echo "$ids" | wc -l) ]] \
  || { cat "$out/reuse.log" >&2; fail "--resume did not reuse every finished transect"; }
same_runs "$out/serial" "$out/stopped" "reused"

# Failing transects beside a good one, three at once: the good one finishes, each failure is
# reported on stderr and in summary.json, the exit status is 1.
rc=0
"$runout" run "$failing" --out "$out/failing" --threads 2 --jobs 3 > "$out/failing.log" 2>&1 || rc=$?
[[ $rc -eq 1 ]] || { cat "$out/failing.log" >&2; fail "a batch with failing transects should exit 1, got $rc"; }
[[ -f $out/failing/tiny/transect.json ]] || fail "the good transect of $failing did not finish"
for bad in short reversed; do
  grep -q "runout: transect $bad failed: " "$out/failing.log" || fail "the failure of $bad is not reported on stderr"
  grep -q "\"transect\": \"$bad\"" "$out/failing/summary.json" || fail "summary.json does not list the failure of $bad"
done
echo "run with 2 transects at once: results identical to one at a time"
