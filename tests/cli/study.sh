#!/usr/bin/env bash
# `runout study` end to end on the tiny scenario (about 200-400 disks, 2 s simulated, a few
# seconds per variant): three particle sizes varied together (dmin_m with dmax_m).
#  - every file is written, one row per variant, the finest variant is the reference and its
#    own errors are exactly 0 (it is compared with itself: no tolerance needed);
#  - a second call reuses the three finished variants (same digests) and gives the same errors;
#  - with two variants at once (--jobs 2) the errors are the same as one after another;
#  - a bad key or value: a message naming the --vary argument, a non-zero exit, nothing written.
# Usage: study.sh RUNOUT SCENARIO OUTDIR
set -uo pipefail
runout=$1 scenario=$2 out=$3
rm -rf "$out" "$out.bad" "$out.err" "$out.jobs"
fail() { echo "FAIL: $*" >&2; exit 1; }
vary='materials.soil.dmin_m,materials.soil.dmax_m=0.4:0.6,0.25:0.4,0.3:0.5'

"$runout" study "$scenario" --vary "$vary" --out "$out" --threads 1 --quiet > "$out.log" 2> "$out.err" \
  || { cat "$out.err" >&2; fail "study failed"; }
for f in study.csv study.md study.json speed_vs_error.png; do
  [[ -s "$out/$f" ]] || fail "$f missing or empty"
done
for v in dmin_m-0.4_dmax_m-0.6 dmin_m-0.25_dmax_m-0.4 dmin_m-0.3_dmax_m-0.5; do
  [[ -f "$out/$v/tiny/transect.json" ]] || fail "variant folder $v/tiny has no transect.json"
done
ls "$out" | grep -q 'tmp' && fail "a temporary file is left in $out"

# Columns by name (line 2 is the header; line 1 a '#' comment). Labels hold no commas.
col() { awk -F, -v name="$1" 'NR == 2 { for (i = 1; i <= NF; ++i) if ($i == name) print i }' "$out/study.csv"; }
rows=$(awk 'NR > 2' "$out/study.csv" | wc -l)
[[ $rows -eq 3 ]] || fail "study.csv has $rows rows, expected 3 (3 variants x 1 transect)"
ref_col=$(col reference) dmin_col=$(col materials.soil.dmin_m)
[[ -n $ref_col && -n $dmin_col ]] || fail "study.csv lacks the reference or the varied-key column"
ref_dmin=$(awk -F, -v r="$ref_col" -v d="$dmin_col" 'NR > 2 && $r == 1 { print $d }' "$out/study.csv")
[[ $ref_dmin == 0.25 ]] || fail "the reference has dmin_m = '$ref_dmin', expected the finest, 0.25"
# Every error column of the reference row is 0 (or empty: no arrival at either run).
for c in $(awk -F, 'NR == 2 { for (i = 1; i <= NF; ++i) if ($i ~ /_error_(m|s)$|_rmse_m$/ && $i !~ /field/) print i }' "$out/study.csv"); do
  v=$(awk -F, -v r="$ref_col" -v c="$c" 'NR > 2 && $r == 1 { print $c }' "$out/study.csv")
  [[ $v == 0 || -z $v ]] || fail "reference row: column $c is '$v', expected 0"
done
# The other rows differ from the reference somewhere (they are other runs).
nonzero=$(awk -F, -v r="$ref_col" -v c="$(col profile_rmse_m)" 'NR > 2 && $r == 0 && $c > 0' "$out/study.csv" | wc -l)
[[ $nonzero -eq 2 ]] || fail "expected a non-zero profile RMSE for both coarser variants"
grep -q '"knee"' "$out/study.json" || fail "study.json has no knee entry"
grep -q '^## Knee' "$out/study.md" || fail "study.md has no knee section"

# Second call: the finished variants are reused, the errors are the same.
cp "$out/study.csv" "$out.first.csv"
"$runout" study "$scenario" --vary "$vary" --out "$out" --threads 1 > /dev/null 2> "$out.err" \
  || fail "second study failed"
reused=$(grep -c 'finished earlier with the same inputs, reused' "$out.err")
[[ $reused -eq 3 ]] || fail "second call reused $reused variants, expected 3"
e=$(col front_error_m)
diff <(cut -d, -f"$e"- "$out.first.csv" | tail -n +3) <(cut -d, -f"$e"- "$out/study.csv" | tail -n +3) \
  || fail "errors differ after reuse"

# The variants two at a time (--jobs 2): the same errors as one after another, and the
# report says how they ran (their wall times shared the machine).
"$runout" study "$scenario" --vary "$vary" --out "$out.jobs" --threads 2 --jobs 2 --quiet > /dev/null 2> "$out.err" \
  || { cat "$out.err" >&2; fail "study --jobs 2 failed"; }
grep -q '"runs_at_once": 2' "$out.jobs/study.json" || fail "study.json does not say 2 runs at once"
grep -q 'Threads: 1 per run, 2 runs side by side' "$out.jobs/study.md" || fail "study.md does not say how the runs went"
diff <(cut -d, -f"$e"- "$out.first.csv" | tail -n +3) <(cut -d, -f"$e"- "$out.jobs/study.csv" | tail -n +3) \
  || fail "errors differ between one variant at a time and two at once"

# Bad key: the scenario's suggestion, the argument named, exit non-zero, nothing written.
"$runout" study "$scenario" --vary 'run.dt_safty=0.5' --out "$out.bad" 2> "$out.err"
rc=$?
[[ $rc -ne 0 ]] || fail "an unknown key was accepted"
grep -q "\-\-vary 'run.dt_safty=0.5'" "$out.err" || fail "the message does not name the --vary argument"
grep -q "did you mean 'run.dt_safety'" "$out.err" || fail "no near-miss suggestion: $(cat "$out.err")"
[[ ! -e "$out.bad" ]] || fail "$out.bad was created for a bad key"
# Bad value (dmin_m must stay below dmax_m = 0.5), next to a good --vary: nothing runs.
"$runout" study "$scenario" --vary 'run.dt_safety=0.5' --vary 'materials.soil.dmin_m=0.2,0.7' \
  --out "$out.bad" 2> "$out.err"
rc=$?
[[ $rc -ne 0 ]] || fail "dmin_m > dmax_m was accepted"
grep -q "\-\-vary 'materials.soil.dmin_m=0.2,0.7' (value 0.7)" "$out.err" \
  || fail "the message does not name the argument and value: $(cat "$out.err")"
grep -q "must be < dmax_m" "$out.err" || fail "the scenario's check is not in the message"
ls "$out.bad"/study.* > /dev/null 2>&1 && fail "study files written for a bad value"
[[ ! -e "$out.bad" ]] || fail "$out.bad was created for a bad value"
echo "study: files, reference row 0, reuse, and bad --vary refused"
