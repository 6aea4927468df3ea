#!/usr/bin/env bash
# Sizes that would exhaust memory or disk are refused up front (issue 8, app/limits.hpp):
# before any packing, simulation or output, with a message that names the scenario file,
# the estimate and the option to raise. "Up front" is checked two ways: the refusal takes
# well under a second (packing the 10 million disks would take hours), and the output
# folder is not even created.
# Usage: limits.sh RUNOUT DATA_DIR OUTDIR
set -uo pipefail
runout=$1 data=$2 out=$3
rm -rf "$out"
mkdir -p "$out/s"
fail() { echo "FAIL: $*" >&2; exit 1; }
cp "$data/tiny_run.toml" "$data/tiny_run_slope.csv" "$out/s/"
# Variants of the tiny run (216 disks of 0.3-0.5 m): sed on a copy, so they stay in step.
variant() {  # variant NAME SED-SCRIPT
  sed -e "$2" "$out/s/tiny_run.toml" > "$out/s/$1.toml"
}
# 1-2 mm disks in the same 22 m^2 body: about 10.2 million (22 x 0.85 / (pi 0.583e-6 m^2),
# plus 26 854 rough-base disks), over the default run.max_particles = 4 000 000.
variant fine 's/^dmin_m = 0.3/dmin_m = 0.001/; s/^dmax_m = 0.5/dmax_m = 0.002/'
# A run.max_particles below the tiny run's estimate (22 x 0.85 / (pi 0.0408) = 146 disks +
# 90 base disks = 235; packed: 216), and one above it.
variant low 's/^\[run\]/[run]\nmax_particles = 200/'
variant high 's/^\[run\]/[run]\nmax_particles = 300/'
# 5 snapshots x 235 particles x 100 bytes = 117 644 bytes > 10 000.
variant snaps 's/^\[output\]/[output]\nmax_snapshot_bytes = 10000/'

# refused NAME EXPECTED-TEXT... -- CMD...: the command fails fast, names each text, writes nothing.
refused() {
  local name=$1; shift
  local texts=()
  while [[ $1 != -- ]]; do texts+=("$1"); shift; done
  shift
  local t0 t1 rc=0
  t0=$(date +%s%N)
  "$@" > "$out/$name.out" 2> "$out/$name.err" || rc=$?
  t1=$(date +%s%N)
  [[ $rc -ne 0 ]] || fail "$name: exit status 0 although over the limit"
  for t in "${texts[@]}"; do
    grep -qF -- "$t" "$out/$name.err" || fail "$name: the message does not say '$t': $(cat "$out/$name.err")"
  done
  # 5 s: the refusal itself takes ~0.1 s here; a shared machine can be slow, but packing
  # 10 million disks (or a calibration sample of 12 million) takes far longer than that.
  (( (t1 - t0) / 1000000 < 5000 )) || fail "$name: took $(( (t1 - t0) / 1000000 )) ms: not refused up front"
  [[ ! -e "$out/$name" ]] || fail "$name: the output folder $out/$name was created"
  echo "$name: refused: $(head -c 160 "$out/$name.err")..."
}

refused run_fine "$out/s/fine.toml" "run.max_particles = 4 000 000" "about 10 230 960 particles" -- \
  "$runout" run "$out/s/fine.toml" --out "$out/run_fine" --quiet
refused prepare_fine "$out/s/fine.toml" "run.max_particles" "about 10 230 960 particles" -- \
  "$runout" prepare "$out/s/fine.toml" --out "$out/prepare_fine"
refused run_low "run.max_particles = 200" "about 235 particles" -- \
  "$runout" run "$out/s/low.toml" --out "$out/run_low" --quiet
refused run_snaps "$out/s/snaps.toml" "output.max_snapshot_bytes = 10 000" "117 644 bytes" -- \
  "$runout" run "$out/s/snaps.toml" --out "$out/run_snaps" --quiet
refused calibrate_big "$data/limits_calibrate.toml" "run.max_particles = 4 000 000" "calibration sample" -- \
  "$runout" calibrate "$data/limits_calibrate.toml" --out "$out/calibrate_big"
# `runout prepare` with flags and no scenario: the default limit, and how to raise it.
refused prepare_flags "run.max_particles = 4 000 000" "run with a scenario file" -- \
  "$runout" prepare --profile "$data/tiny_run_slope.csv" --from 2 --to 24 --soil-thickness 1 \
  --dmin 0.001 --dmax 0.002 --out "$out/prepare_flags" --no-settle

# Raised above the estimate, the same slope is packed (no settling: fast).
"$runout" prepare "$out/s/high.toml" --out "$out/prepare_high" --no-settle > /dev/null \
  || fail "prepare with run.max_particles = 300 was refused"
[[ -f "$out/prepare_high/prepare.json" ]] || fail "prepare with run.max_particles = 300 wrote no prepare.json"
echo "limits: refused up front with the option named; accepted when raised"
