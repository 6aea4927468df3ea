#!/usr/bin/env bash
# `run.skin_m`, the neighbour lists' Verlet skin (a speed option), reaches the kernel: the
# tiny run reports its skin in transect.json (neighbour_lists.skin_m): by default 0.2 x the
# largest radius (dmax_m = 0.5 m: 0.05 m), else the value given; a skin 4x larger rebuilds
# the lists less often (a build when some disk may have moved half a skin).
# Usage: run_skin.sh RUNOUT SCENARIO OUTDIR
set -uo pipefail
runout=$1 scenario=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
num() { grep -A4 '"neighbour_lists"' "$2" | grep -o "\"$1\": [0-9.e+-]*" | head -1 | awk '{ print $2 }'; }
data=$(cd "$(dirname "$scenario")" && pwd)
sed -e "s|^csv = \"|csv = \"$data/|" -e 's/^\[run\]$/[run]\nskin_m = 0.2/' "$scenario" > "$out/skin.toml"
grep -q '^skin_m = 0.2$' "$out/skin.toml" || fail "could not set run.skin_m in the copy of $scenario"
"$runout" run "$scenario" --out "$out/default" --threads 1 --quiet > /dev/null || fail "the default run failed"
"$runout" run "$out/skin.toml" --out "$out/skin" --threads 1 --quiet > /dev/null || fail "the run with skin_m = 0.2 failed"
d=$out/default/tiny/transect.json s=$out/skin/tiny/transect.json
sd=$(num skin_m "$d") ss=$(num skin_m "$s") bd=$(num builds "$d") bs=$(num builds "$s")
[[ -n $sd && -n $ss && -n $bd && -n $bs ]] || fail "transect.json lacks neighbour_lists.skin_m or .builds"
awk -v a="$sd" 'BEGIN { exit !(a > 0.0499999 && a < 0.0500001) }' || fail "default skin $sd m, expected 0.05 m"
awk -v a="$ss" 'BEGIN { exit !(a == 0.2) }' || fail "skin $ss m, expected the 0.2 m given"
(( bs < bd )) || fail "skin 0.2 m: $bs list builds, not fewer than the default's $bd"
echo "skin reaches the kernel: $sd m ($bd builds), $ss m ($bs builds)"
