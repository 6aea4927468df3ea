#!/usr/bin/env bash
# Determinism (issue 8): the same scenario run twice, with the same seed and thread count,
# gives identical numbers in summary.json (wall times aside) and identical result files.
# Two threads, so that the OpenMP force loops are part of what is compared.
# Usage: run_twice.sh RUNOUT SCENARIO OUTDIR
set -uo pipefail
runout=$1 scenario=$2 out=$3
rm -rf "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
for k in 1 2; do
  "$runout" run "$scenario" --out "$out/$k" --threads 2 --quiet > /dev/null 2>&1 || fail "run $k failed"
done
# summary.json is written by nlohmann::json with one key a line: dropping the wall-time lines
# (wall_s, runout_wall_s) leaves every number of the results.
diff <(grep -v 'wall_s"' "$out/1/summary.json") <(grep -v 'wall_s"' "$out/2/summary.json") \
  || fail "summary.json differs between two runs of the same scenario"
grep -q '"front_station_m"' "$out/1/summary.json" || fail "summary.json holds no transect result"
# run.h5 too: its datasets record no creation times (io::h5::untimed_dataset()), so the same
# numbers are the same bytes.
for f in envelopes.csv series.csv run.h5; do
  cmp "$out/1/tiny/$f" "$out/2/tiny/$f" || fail "$f differs between two runs"
done
echo "run twice: identical summary.json and results"
