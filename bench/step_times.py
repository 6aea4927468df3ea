#!/usr/bin/env python3
"""Where a benchmark run's time goes, step by step: `runout bench --step-times`.

Runs `runout bench` on the scene of ../shared/bench/lammps/in.bench with the step clock on
(core::StepClock: when each step started, on the thread that leads it, and when each list
build ran), alternating the thread counts within each rep, and splits each run's time into:
- plain steps (no list build in their span): their median, mean and 90th/99th percentiles,
  and the tail, the time they took beyond their median;
- steps with a build (the build, the force pass after it, and on a team the exit from and
  re-entry into its region), and the builds alone.
Then, per rep, the ratios of the first thread count to each other (1 -> 2 threads: the
speed-up of the whole run, of the median plain step, of the mean plain step, and of the
steps with a build), and their medians over the reps. Throughput is the benchmark's figure;
the median step says what a step costs when the host leaves it alone.

usage: bench/step_times.py [--size 5000] [--law hooke] [--steps 5000] [--reps 3]
                           [--threads 1 2] [--out bench/results/FILE.json]
       bench/step_times.py --files A.json B.json ...   (summaries of files already written)
Needs build/bin/runout and build/bench-data/block_SIZE.data (bench/kernel_vs_lammps.py
makes the data files).
"""
import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
RUNOUT = REPO / "build" / "bin" / "runout"
DATA = REPO / "build" / "bench-data"


def percentile(sorted_values, q):
    """The q-quantile (0..1) of sorted values, by the nearest rank."""
    k = min(len(sorted_values) - 1, max(0, round(q * (len(sorted_values) - 1))))
    return sorted_values[k]


def summarise(clock):
    """Times of one run from its step clock [us unless named _s]."""
    starts = clock["step_start_s"]
    if not starts:
        raise ValueError("no steps in the step clock")
    ends = starts[1:] + [clock["end_s"]]
    builds = [b for b in clock["build_start_s"] if b >= starts[0]]  # not the construction's
    plain, with_build = [], []
    b = 0
    for s, e in zip(starts, ends):
        has = False
        while b < len(builds) and builds[b] < e:
            has = has or builds[b] >= s
            b += 1
        (with_build if has else plain).append(1e6 * (e - s))
    build_own = [1e6 * (e - s) for s, e in zip(clock["build_start_s"], clock["build_end_s"]) if s >= starts[0]]
    q = sorted(plain)
    med = statistics.median(q)
    total = 1e6 * (clock["end_s"] - starts[0])
    tail = sum(d - med for d in q if d > med)
    return {
        "threads": clock["threads"],
        "steps": len(starts),
        "seconds": total * 1e-6,
        "plain_steps": len(q),
        "plain_median_us": med,
        "plain_mean_us": statistics.fmean(q),
        "plain_p90_us": percentile(q, 0.90),
        "plain_p99_us": percentile(q, 0.99),
        "plain_max_us": q[-1],
        "plain_tail_share": tail / total,  # time beyond the median, of the whole run
        "build_steps": len(with_build),
        "build_step_mean_us": statistics.fmean(with_build) if with_build else 0.0,
        "build_step_median_us": statistics.median(with_build) if with_build else 0.0,
        "build_step_max_us": max(with_build) if with_build else 0.0,
        "build_median_us": statistics.median(build_own) if build_own else 0.0,
        "build_step_share": sum(with_build) / total,
    }


def show(s):
    print(f"  {s['threads']} thread(s): {s['steps']} steps in {s['seconds'] * 1e3:.1f} ms; plain steps "
          f"median {s['plain_median_us']:.1f} us, mean {s['plain_mean_us']:.1f}, p90 {s['plain_p90_us']:.1f}, "
          f"p99 {s['plain_p99_us']:.1f}, max {s['plain_max_us']:.0f}; tail {100 * s['plain_tail_share']:.1f} % "
          f"of the run; {s['build_steps']} steps with a build, median {s['build_step_median_us']:.1f} us, "
          f"mean {s['build_step_mean_us']:.1f}, max {s['build_step_max_us']:.0f} "
          f"({100 * s['build_step_share']:.1f} % of the run), builds alone median {s['build_median_us']:.1f} us")


RATIOS = {  # name: the time whose ratio (first thread count over the other) is taken
    "run": "seconds",
    "plain median": "plain_median_us",
    "plain mean": "plain_mean_us",
    "build steps": "build_step_mean_us",
}


def ratios(base, other):
    return {name: base[key] / other[key] if other[key] > 0 else float("nan") for name, key in RATIOS.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", type=int, default=5000)
    ap.add_argument("--law", choices=["hooke", "rolling"], default="hooke")
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--out", type=Path, help="write the summaries and ratios here (JSON)")
    ap.add_argument("--files", type=Path, nargs="+", help="summarise these step-clock files; run nothing")
    a = ap.parse_args()

    if a.files:
        for f in a.files:
            try:
                clock = json.loads(f.read_text())
                s = summarise(clock)
            except (OSError, ValueError, KeyError, TypeError) as e:
                raise SystemExit(f"{f}: not a step-clock file from `runout bench --step-times` ({e})")
            print(f)
            show(s)
        return 0

    data = DATA / f"block_{a.size}.data"
    if not data.exists():
        raise SystemExit(f"{data} is missing: bench/kernel_vs_lammps.py --sizes {a.size} makes it")
    reps = []
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(a.reps):
            order = a.threads if r % 2 == 0 else a.threads[::-1]  # neither count always first
            rep = {}
            for t in order:
                f = Path(tmp) / f"steps_{t}.json"
                out = subprocess.run([str(RUNOUT), "bench", "--data", str(data), "--law", a.law, "--steps",
                                      str(a.steps), "--threads", str(t), "--step-times", str(f)],
                                     capture_output=True, text=True, check=True).stdout
                s = summarise(json.loads(f.read_text()))
                s["particle_steps_per_second"] = json.loads(out)["particle_steps_per_second"]
                rep[t] = s
            print(f"rep {r + 1}")
            for t in a.threads:
                show(rep[t])
            reps.append(rep)
    base = a.threads[0]
    result = {"size": a.size, "law": a.law, "steps": a.steps, "threads": a.threads,
              "reps": [{str(t): s for t, s in rep.items()} for rep in reps], "ratios": {}}
    for t in a.threads[1:]:
        per = [ratios(rep[base], rep[t]) for rep in reps]
        med = {name: statistics.median(p[name] for p in per) for name in RATIOS}
        result["ratios"][f"{base}->{t}"] = {"per_rep": per, "median": med}
        print(f"{base} -> {t} threads, median of {a.reps} reps: " +
              ", ".join(f"{name} {v:.3f}" for name, v in med.items()))
    if a.out:  # whole or not at all
        tmp = a.out.with_name(a.out.name + ".tmp")
        tmp.write_text(json.dumps(result, indent=1) + "\n")
        tmp.replace(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
