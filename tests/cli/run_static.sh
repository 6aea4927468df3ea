#!/usr/bin/env bash
# The static stop (`run.stop_static_s`, app/run/static_watch.hpp) on a flow that comes to
# rest: the run ends early, with reason "static", no sooner than the first second after
# the trigger plus the window; its envelopes of maxima over time (flow height, velocity,
# pressure, arrival) are byte-identical to those of the run to the full duration (the flow
# was over before the window began), and its deposit depths within 1 mm of them: after the
# window the disks only tremble in place (no disk moved its radius in 5 s), while a deposit
# still moving changes depths by the order of a diameter (0.5-0.8 m here). Stopped inside
# the window by --stop-after-steps and resumed, it stops at the same step with the same
# bytes (the window is in the checkpoint).
# Usage: run_static.sh RUNOUT SCENARIO OUTDIR
set -uo pipefail
runout=$1 scenario=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
num() { grep -o "\"$1\": [0-9.e+-]*" "$2" | head -1 | awk '{ print $2 }'; }

# The same scenario without the stop (its CSV path made absolute for the copy).
data=$(cd "$(dirname "$scenario")" && pwd)
sed -e 's/^stop_static_s = .*/stop_static_s = 0.0/' -e "s|^csv = \"|csv = \"$data/|" "$scenario" > "$out/full.toml"
window=$(grep -o '^stop_static_s = [0-9.]*' "$scenario" | awk '{ print $3 }')
duration=$(grep -o '^duration_s = [0-9.]*' "$scenario" | awk '{ print $3 }')
[[ -n $window && -n $duration ]] || fail "$scenario should set run.stop_static_s and run.duration_s"

"$runout" run "$scenario" --out "$out/static" --threads 1 --quiet > /dev/null || fail "the run with the static stop failed"
"$runout" run "$out/full.toml" --out "$out/full" --threads 1 --quiet > /dev/null || fail "the full run failed"
s=$out/static/tiny/transect.json f=$out/full/tiny/transect.json
grep -q '"stop_reason": "static"' "$s" || fail "the run did not stop as static ($(grep -o '"stop_reason": "[^"]*"' "$s"))"
grep -q '"stop_reason": "duration"' "$f" || fail "the full run did not run its duration"
t_static=$(num simulated_s "$s")
awk -v t="$t_static" -v w="$window" -v d="$duration" 'BEGIN { exit !(t >= 1 + w - 1e-6 && t < d - 1) }' \
  || fail "stopped at $t_static s: not within [1 + $window s, $duration s)"
# Envelopes: maxima over time identical; deposit depths within 1 mm.
paste -d, <(grep -v '^#' "$out/static/tiny/envelopes.csv") <(grep -v '^#' "$out/full/tiny/envelopes.csv") |
  awk -F, 'NR == 1 { next }
           { for (k = 1; k <= 7; ++k) if (k != 5 && $k != $(k + 7)) { print "column " k " differs at station " $1 ": " $k " against " $(k + 7); bad = 1 }
             d = $5 - $12; if (d < 0) d = -d; if (d > 1e-3) { print "deposit depth differs by " d " m at station " $1; bad = 1 }
             if (d > worst) worst = d }
           END { printf "largest deposit depth difference %.2e m\n", worst; exit bad }' > "$out/compare.txt" \
  || { cat "$out/compare.txt" >&2; fail "the static run's envelopes differ from the full run's"; }
cat "$out/compare.txt"

# Stopped inside the window, then resumed: the same step, the same bytes.
dt=$(num dt_s "$s")
stop_at=$(awk -v t="$t_static" -v w="$window" -v dt="$dt" 'BEGIN { printf "%d", (t - 0.5 * w) / dt }')
rc=0
"$runout" run "$scenario" --out "$out/resumed" --threads 1 --quiet --stop-after-steps "$stop_at" > /dev/null || rc=$?
[[ $rc -eq 3 ]] || fail "--stop-after-steps $stop_at should exit 3 (incomplete), got $rc"
"$runout" run "$scenario" --out "$out/resumed" --threads 1 --quiet --resume > /dev/null || fail "--resume failed"
grep -q '"resumed": true' "$out/resumed/tiny/transect.json" || fail "the run did not resume from its checkpoint"
for f in envelopes.csv series.csv run.h5; do
  cmp -s "$out/static/tiny/$f" "$out/resumed/tiny/$f" || fail "$f differs between the straight and the resumed run"
done
echo "static stop at $t_static s of $duration (stopped at step $stop_at, resumed): same results"
