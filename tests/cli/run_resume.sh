#!/usr/bin/env bash
# `runout run` killed with SIGKILL in the middle of a run, then `--resume`, ends with the
# same numbers as an uninterrupted run (bit for bit: the checkpoint holds the kernel's whole
# state); and so does a run stopped cleanly by --stop-after-steps and resumed.
# Usage: run_resume.sh RUNOUT SCENARIO OUTDIR
set -euo pipefail
runout=$1 scenario=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
same() {  # the result files of two runs must be identical
  for f in envelopes.csv series.csv; do
    cmp "$1/tiny/$f" "$2/tiny/$f" || fail "$f differs between $1 and $2"
  done
  # transect.json: identical but for the wall time and the resumed flag (one key a line).
  diff <(grep -v 'wall_s"\|"resumed"' "$1/tiny/transect.json") \
       <(grep -v 'wall_s"\|"resumed"' "$2/tiny/transect.json") || fail "transect.json differs"
}

"$runout" run "$scenario" --out "$out/straight" --threads 1 --quiet

# Killed: checkpoints every 0.05 s of wall time; SIGKILL once the first one exists.
"$runout" run "$scenario" --out "$out/killed" --threads 1 --quiet --checkpoint-every 0.05 &
pid=$!
for _ in $(seq 1 2000); do
  [[ -f "$out/killed/tiny/checkpoint.h5" ]] && break
  kill -0 "$pid" 2>/dev/null || fail "the run ended before it wrote a checkpoint"
  sleep 0.01
done
[[ -f "$out/killed/tiny/checkpoint.h5" ]] || fail "no checkpoint after 20 s"
kill -9 "$pid"
wait "$pid" 2>/dev/null && fail "the killed run exited normally" || true
[[ -f "$out/killed/tiny/transect.json" ]] && fail "the killed run left a finished result"
ls "$out/killed/tiny/" | grep -q 'tmp-' && echo "note: a temporary file of the killed write is left (expected after SIGKILL)"
"$runout" run "$scenario" --out "$out/killed" --threads 1 --quiet --resume
grep -q '"resumed": true' "$out/killed/tiny/transect.json" || fail "the run did not resume from its checkpoint"
same "$out/straight" "$out/killed"

# Stopped cleanly after 5000 steps, then resumed.
rc=0
"$runout" run "$scenario" --out "$out/stopped" --threads 1 --quiet --stop-after-steps 5000 || rc=$?
[[ $rc -eq 3 ]] || fail "--stop-after-steps should exit 3 (incomplete), got $rc"
[[ -f "$out/stopped/tiny/checkpoint.h5" ]] || fail "no checkpoint after --stop-after-steps"
"$runout" run "$scenario" --out "$out/stopped" --threads 1 --quiet --resume
same "$out/straight" "$out/stopped"
[[ -f "$out/stopped/tiny/checkpoint.h5" ]] && fail "the checkpoint is left after a finished run"
echo "resume: identical results"
