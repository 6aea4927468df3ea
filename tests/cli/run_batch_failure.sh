#!/usr/bin/env bash
# A batch where one transect fails: the others finish, the failure is reported in
# summary.json with its message, and the exit status is non-zero.
# Usage: run_batch_failure.sh RUNOUT SCENARIO OUTDIR
set -uo pipefail
runout=$1 scenario=$2 out=$3
rm -rf "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
"$runout" run "$scenario" --out "$out" --threads 1 --quiet 2> "$out.err"
rc=$?
[[ $rc -ne 0 ]] || fail "exit status 0 although transect 'short' cannot be built"
[[ -f "$out/tiny/transect.json" ]] || fail "the good transect did not finish"
grep -q '"transect": "short"' "$out/summary.json" || fail "summary.json does not list the failure"
grep -q "beyond the end of transect 'short'" "$out/summary.json" || fail "the failure's message is not in summary.json"
grep -q "transect short failed" "$out.err" || fail "the failure is not reported on stderr"
# A profile listed from the toe up: refused before any work, not run the wrong way round.
grep -q '"transect": "reversed"' "$out/summary.json" || fail "summary.json does not list the reversed transect"
# z = 34.641 x / 60 at the source's ends, 5 and 45 m: 2.89 and 25.98 m.
grep -q "transect 'reversed': the ground rises across the source, from z = 2.89 m at slope.source_from_m = 5 m to 25.98 m at source_to_m = 45 m; stations must grow downslope" "$out/summary.json" \
  || { cat "$out/summary.json" >&2; fail "the reversed transect's failure does not say that the ground rises, and where"; }
[[ ! -e $out/reversed/transect.json ]] || fail "the reversed transect was run"
echo "batch: good transect finished, failure reported, exit $rc"
