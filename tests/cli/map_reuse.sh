#!/usr/bin/env bash
# What `runout map` does with a transect folder it finds (docs/outputs.md, "runout map"):
# - finished (transect.json with the same inputs): reused, not run again;
# - an envelopes.csv with no transect.json: made by another tool, used as it is;
# - the same, but with outputs.incomplete beside it (a run of this tool stopped while
#   writing its outputs: killed, or a full disk): run again, and with --no-run refused
#   with a message that names the file.
# Usage: map_reuse.sh RUNOUT SCENARIO OUTDIR
set -uo pipefail
runout=$1 scenario=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
runs() { grep -c 'running it' "$1"; }  # transect runs a log reports

"$runout" map "$scenario" --out "$out/m" --threads 1 > "$out/first.log" 2>&1 \
  || { cat "$out/first.log" >&2; fail "the first runout map failed"; }
line=$(find "$out/m" -mindepth 2 -maxdepth 2 -path '*/ensemble' -prune -o -name transect.json -print | head -1)
[[ -n $line ]] || fail "the first runout map left no transect.json"
dir=$(dirname "$line") id=$(basename "$(dirname "$line")")
cp "$dir/envelopes.csv" "$out/envelopes.ref"
[[ ! -e $dir/outputs.incomplete ]] || fail "a finished transect kept outputs.incomplete"

# Finished: nothing runs.
"$runout" map "$scenario" --out "$out/m" --threads 1 > "$out/again.log" 2>&1 \
  || { cat "$out/again.log" >&2; fail "the second runout map failed"; }
[[ $(runs "$out/again.log") -eq 0 ]] || fail "a finished result was run again: $(cat "$out/again.log")"

# A stopped run's outputs: refused with --no-run, run again without it.
rm "$dir/transect.json"
echo "stopped" > "$dir/outputs.incomplete"
if "$runout" map "$scenario" --out "$out/m" --threads 1 --no-run > "$out/norun.log" 2>&1; then
  fail "--no-run used the envelopes of a stopped run"
fi
grep -qF "$id/outputs.incomplete" "$out/norun.log" || { cat "$out/norun.log" >&2; fail "no message naming $id/outputs.incomplete"; }
"$runout" map "$scenario" --out "$out/m" --threads 1 > "$out/rerun.log" 2>&1 \
  || { cat "$out/rerun.log" >&2; fail "runout map after a stopped run failed"; }
[[ $(runs "$out/rerun.log") -eq 1 ]] || fail "expected the stopped transect alone to run again: $(cat "$out/rerun.log")"
grep -q "$id.*running it" "$out/rerun.log" || fail "transect $id was not the one run again"
[[ -f $dir/transect.json && ! -e $dir/outputs.incomplete ]] || fail "the run again did not finish $id's folder"
cmp -s "$dir/envelopes.csv" "$out/envelopes.ref" || fail "$id's envelopes differ from the first run's (same inputs, 1 thread)"

# Made by another tool: an envelopes.csv alone is used as it is.
rm "$dir/transect.json"
"$runout" map "$scenario" --out "$out/m" --threads 1 > "$out/given.log" 2>&1 \
  || { cat "$out/given.log" >&2; fail "runout map with a given envelopes.csv failed"; }
[[ $(runs "$out/given.log") -eq 0 ]] || fail "a given envelopes.csv was run over: $(cat "$out/given.log")"
cmp -s "$dir/envelopes.csv" "$out/envelopes.ref" || fail "the given envelopes.csv was changed"
echo "map reuse: finished reused, stopped run again, given used as is"
