#!/usr/bin/env bash
# Determinism of batches over MPI ranks (issues 6 and 8): `runout map` on a scenario with two
# DEM transects and a two-member ensemble (four transect runs: the scenario's two, and two
# for the member that differs from it), once serially and once with `mpirun -np 2`, gives
# byte-identical rasters, envelopes and map.json. Each transect's numbers depend only on its
# inputs and the thread count (1 here), not on the rank that runs it, so any difference is a
# bug. Also checks that both ranks did run transects, that unbound ranks without a thread
# count share the cores instead of each taking them all, and that a failed rank's error ends
# the job with a non-zero status instead of leaving the other rank waiting.
# Usage: map_mpi.sh RUNOUT MPIEXEC SCENARIO OUTDIR
set -uo pipefail
runout=$1 mpiexec=$2 scenario=$3 out=$4
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
# shellcheck source=map_compare.sh
source "$(dirname "$0")/map_compare.sh"
# CI runs as root; Open MPI refuses that unless told. --oversubscribe: 2 ranks even where
# fewer slots are detected.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi=("$mpiexec" --oversubscribe -np 2)
# Under AddressSanitizer (make test-asan) the Open MPI runtime's own allocations, made by
# components it dlopens and unloads again, are reported as leaks in "<unknown module>" that
# no suppression can name; leak checking is therefore off for the processes mpirun starts
# (memory errors are still caught). The serial runs keep it.
mpi_env=(env "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0")

"$runout" map "$scenario" --out "$out/serial" --threads 1 > "$out/serial.log" 2>&1 \
  || { cat "$out/serial.log" >&2; fail "serial runout map failed"; }
"${mpi_env[@]}" "${mpi[@]}" "$runout" map "$scenario" --out "$out/mpi" --threads 1 > "$out/mpi.log" 2>&1 \
  || { cat "$out/mpi.log" >&2; fail "mpirun -np 2 runout map failed"; }

grep -q '^\[rank 0/2\] .*running it' "$out/mpi.log" || fail "rank 0 ran no transect"
grep -q '^\[rank 1/2\] .*running it' "$out/mpi.log" || fail "rank 1 ran no transect"
same_maps "$out/serial" "$out/mpi" "2-rank run"
n=$compared
[[ -f $out/serial/exceedance_strong.tif ]] || fail "no exceedance raster"

# No thread count anywhere (no --threads, no run.threads, no OMP_NUM_THREADS) and no binding
# (--bind-to none: each rank sees every core): the two ranks share the cores, one run at a
# time each, not a run per core each (4 runs on 2 cores); the same maps.
data=$(cd "$(dirname "$scenario")" && pwd)
sed -e '/^threads = /d' -e "s|\"\.\./|\"$data/../|" "$scenario" > "$out/no_threads.toml"
grep -q '^threads' "$out/no_threads.toml" && fail "the scenario copy still sets run.threads"
"$runout" map "$out/no_threads.toml" --out "$out/serial_copy" --threads 1 > "$out/serial_copy.log" 2>&1 \
  || { cat "$out/serial_copy.log" >&2; fail "serial runout map of the scenario's copy failed"; }
(unset OMP_NUM_THREADS; "${mpi_env[@]}" "${mpi[@]}" --bind-to none "$runout" map "$out/no_threads.toml" \
   --out "$out/unbound" > "$out/unbound.log" 2>&1) \
  || { cat "$out/unbound.log" >&2; fail "mpirun --bind-to none runout map without a thread count failed"; }
grep -q 'runs at once' "$out/unbound.log" \
  && { cat "$out/unbound.log" >&2; fail "unbound ranks without a thread count each ran several runs at once"; }
same_maps "$out/serial_copy" "$out/unbound" "2-rank run without binding or thread count"

# A bad scenario under mpirun: every rank reports it and the job ends non-zero, promptly.
printf '[site]\nname = "bad"\n[run]\nduration_s = -1\n' > "$out/bad.toml"
if timeout 60 "${mpi_env[@]}" "${mpi[@]}" "$runout" map "$out/bad.toml" --out "$out/bad" > "$out/bad.log" 2>&1; then
  fail "a bad scenario under mpirun exited 0"
fi
grep -q 'duration_s' "$out/bad.log" || { cat "$out/bad.log" >&2; fail "no message naming duration_s"; }
# Another command under mpirun would run twice over the same files: refused on every rank.
if "${mpi_env[@]}" "${mpi[@]}" "$runout" run "$scenario" --out "$out/run" > "$out/run.log" 2>&1; then
  fail "runout run under mpirun -np 2 exited 0"
fi
grep -q 'only `runout map` runs over MPI ranks' "$out/run.log" || { cat "$out/run.log" >&2; fail "no message for runout run under mpirun"; }
[[ -e $out/run ]] && fail "runout run under mpirun wrote $out/run"
echo "map over 2 MPI ranks: $n files identical to the serial run"
