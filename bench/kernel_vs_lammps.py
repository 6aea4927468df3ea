#!/usr/bin/env python3
"""Side-by-side kernel benchmark: runout against LAMMPS on the same machine, same time.

Runs ../shared/bench/lammps/in.bench (dam break of a settled slab on a 30 degree incline)
with LAMMPS and the same scene with `runout bench`, interleaved, and reports medians and
ratios of particle-steps per second, the 1 -> 2 thread speed-up, peak memory per particle
and the front advance (max x of the particle centres, end minus start) after 5000 steps.

usage: bench/kernel_vs_lammps.py [--sizes 5000 20000 80000] [--reps 3] [--steps 2000]
                                 [--front-steps 5000] [--pinned] [--twins]
                                 [--out bench/results/FILE.json]
--pinned adds, to each rep, runout on 1 thread pinned to each CPU in turn (taskset): on a
shared host one vCPU can be much slower than another for minutes, and an unpinned 1-thread
run lands on either, which moves the 1 -> 2 figure; these runs show both.
Each rep also records the host's core-to-core round trip of a cache line before and after
it (build/bin/runout_core_to_core): on a shared host it moves from minute to minute, and the
2-thread runs pay it at every step's synchronisation.
--twins adds, to each rep, two independent 1-thread runouts at once, one pinned to each of
the first two CPUs: their summed rate over the 1-thread rate of the same rep is what the
machine gives two threads with no synchronisation at all (the host's 1 -> 2 ceiling; on a
shared host a busy vCPU can slow the other).
Needs the data files from bench/lammps/prep.sh (made here if missing) and `lmp`, `mpirun`.
"""
import argparse
import datetime
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
DECKS = Path(os.environ.get("LAMMPS_DECKS", REPO.parent / "shared" / "bench" / "lammps"))
RUNOUT = REPO / "build" / "bin" / "runout"
CORE_TO_CORE = REPO / "build" / "bin" / "runout_core_to_core"


def run_lammps(data_dir, n, law, steps, ranks):
    log = data_dir / f"lmp_{n}_{law}_{ranks}.log"
    cmd = ["lmp", "-in", "in.bench", "-var", "N", str(n), "-var", "model", law,
           "-var", "nsteps", str(steps), "-log", str(log), "-screen", "none"]
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--bind-to", "none", "-np", str(ranks)] + cmd
    env = dict(os.environ, OMP_NUM_THREADS="1")
    subprocess.run(cmd, cwd=data_dir, check=True, env=env, stdout=subprocess.DEVNULL)
    text = log.read_text()
    loop = float(re.search(r"Loop time of ([0-9.eE+-]+) on", text).group(1))
    # thermo rows: step atoms ke c_xmax c_cavg
    rows = re.findall(r"^\s*(\d+)\s+(\d+)\s+([0-9.eE+-]+)\s+([0-9.eE+-]+)\s+([0-9.eE+-]+)\s*$",
                      text, re.M)
    xs = [float(r[3]) for r in rows]
    return {"seconds": loop, "psps": n * steps / loop, "max_x_start": xs[0], "max_x_end": xs[-1]}


def runout_cmd(data_dir, n, law, steps, threads, cpu=None):
    """`runout bench` on the scene of N disks, pinned to cpu (taskset) when given."""
    pin = ["taskset", "-c", str(cpu)] if cpu is not None else []
    return pin + [str(RUNOUT), "bench", "--data", str(data_dir / f"block_{n}.data"),
                  "--law", law, "--steps", str(steps), "--threads", str(threads)]


def run_runout(data_dir, n, law, steps, threads, cpu=None):
    out = subprocess.run(runout_cmd(data_dir, n, law, steps, threads, cpu),
                         check=True, capture_output=True, text=True).stdout
    d = json.loads(out)
    return {"seconds": d["seconds"], "psps": d["particle_steps_per_second"],
            "max_x_start": d["max_x_start"], "max_x_end": d["max_x_end"],
            "peak_bytes": d["peak_memory_bytes"], "baseline_bytes": d["baseline_memory_bytes"],
            "anon_bytes": d["anon_memory_bytes"], "baseline_anon_bytes": d["baseline_anon_memory_bytes"],
            "phases": {k: d[f"seconds_{k}"] for k in ("drift", "rebuild", "forces")}}


def run_runout_twins(data_dir, n, law, steps, cpus):
    """Two 1-thread runs at once, pinned to cpus[0] and cpus[1]; their summed rate."""
    cmds = [runout_cmd(data_dir, n, law, steps, 1, cpu=c) for c in cpus[:2]]
    procs = [subprocess.Popen(c, stdout=subprocess.PIPE, text=True) for c in cmds]
    outs = [p.communicate()[0] for p in procs]
    for c, p in zip(cmds, procs):
        if p.returncode != 0:
            raise subprocess.CalledProcessError(p.returncode, c)
    rates = [json.loads(o)["particle_steps_per_second"] for o in outs]
    return {"psps": sum(rates), "each": rates}


def core_to_core_ns():
    """The host's cache-line round trip between the first two CPUs now [ns] (None on one)."""
    if len(os.sched_getaffinity(0)) < 2:
        return None
    out = subprocess.run([str(CORE_TO_CORE)], check=True, capture_output=True, text=True).stdout
    return json.loads(out)["round_trip_ns"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[5000, 20000, 80000])
    ap.add_argument("--laws", nargs="+", default=["hooke", "rolling"])
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--steps", type=int, default=2000, help="steps of the timed runs")
    ap.add_argument("--front-steps", type=int, default=5000, help="steps of the front check")
    ap.add_argument("--data", type=Path, default=REPO / "build" / "bench-data")
    ap.add_argument("--pinned", action="store_true",
                    help="also run runout on 1 thread pinned to each CPU, every rep")
    ap.add_argument("--twins", action="store_true",
                    help="also run two 1-thread runouts at once on two CPUs, every rep")
    ap.add_argument("--out", type=Path,
                    default=REPO / "bench" / "results" / f"kernel-{datetime.date.today()}.json")
    a = ap.parse_args()
    for tool in ("lmp", "mpirun"):
        if shutil.which(tool) is None:
            sys.exit(f"error: '{tool}' not found: run scripts/setup.sh --bench")
    for exe in (RUNOUT, CORE_TO_CORE):
        if not exe.exists():
            sys.exit(f"error: {exe} not found: run make build")
    a.data.mkdir(parents=True, exist_ok=True)
    missing = [n for n in a.sizes if not (a.data / f"block_{n}.data").exists()]
    if missing:
        subprocess.run([str(REPO / "bench" / "lammps" / "prep.sh"), str(a.data)] +
                       [str(n) for n in missing], check=True)
    shutil.copy(DECKS / "in.bench", a.data / "in.bench")

    results = {"date": str(datetime.date.today()), "machine": platform.node(),
               "cpu": next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo")
                            if l.startswith("model name")), "?"),
               "nproc": os.cpu_count(), "steps": a.steps, "reps": a.reps, "cases": []}
    for n in a.sizes:
        for law in a.laws:
            case = {"particles": n, "law": law}
            # Each rep runs the four jobs (runout and LAMMPS, 1 and 2 threads) back to back,
            # so that they see the same machine state, in an order that rotates from rep to
            # rep: on this shared host the first job of a round tends to run faster.
            jobs = [("runout", 1), ("runout", 2), ("lammps", 1), ("lammps", 2)]
            allowed = sorted(os.sched_getaffinity(0))  # the CPUs this process may use
            cpus = allowed if a.pinned else []
            pinned_to = {f"runout-cpu{k}": k for k in cpus}
            jobs += [(tool, 1) for tool in pinned_to]
            twin_cpus = allowed[:2] if a.twins else []
            if a.twins and len(twin_cpus) < 2:
                sys.exit(f"error: --twins needs two CPUs; this process may use only {allowed}")
            if twin_cpus:
                jobs.append(("runout-twins", 1))
            runs = {job: [] for job in jobs}
            latency = []  # per rep: the core-to-core round trip before and after it [ns]
            for rep in range(a.reps):
                m = rep % len(jobs)
                latency.append([core_to_core_ns()])
                for tool, threads in jobs[m:] + jobs[:m]:
                    if tool in pinned_to:
                        r = run_runout(a.data, n, law, a.steps, 1, cpu=pinned_to[tool])
                    elif tool == "runout-twins":
                        r = run_runout_twins(a.data, n, law, a.steps, twin_cpus)
                    else:
                        run = run_runout if tool == "runout" else run_lammps
                        r = run(a.data, n, law, a.steps, threads)
                    runs[(tool, threads)].append(r)
                latency[-1].append(core_to_core_ns())
            # The team's waits and its reads of the other thread's disks go through such
            # transfers, so the 1 -> 2 figure of a rep is read against the round trip of
            # its minutes (bench/RESULTS.md, run 26).
            case["core_to_core_ns"] = latency
            if cpus:
                case["pinned_cpus"] = cpus
            for k in cpus:
                pinned = runs[(f"runout-cpu{k}", 1)]
                case[f"runout_psps_1_cpu{k}"] = statistics.median(r["psps"] for r in pinned)
                case[f"runout_all_1_cpu{k}"] = [r["psps"] for r in pinned]
                # 2 threads against 1 on this CPU, per rep (same minutes), median.
                case[f"runout_speedup_vs_cpu{k}"] = statistics.median(
                    r2["psps"] / r1["psps"] for r1, r2 in zip(pinned, runs[("runout", 2)]))
            if twin_cpus:
                twins = runs[("runout-twins", 1)]
                case["twin_cpus"] = twin_cpus
                case["twins_all"] = [r["each"] for r in twins]
                # Two independent jobs against one, per rep, median: the host's ceiling.
                case["twins_ceiling"] = statistics.median(
                    r2["psps"] / r1["psps"] for r1, r2 in zip(runs[("runout", 1)], twins))
                # The 2-thread run against the two jobs of the same rep.
                case["runout_2_of_twins"] = statistics.median(
                    r2["psps"] / rt["psps"] for rt, r2 in zip(twins, runs[("runout", 2)]))
            for tool in ("runout", "lammps"):
                # 1 -> 2 speed-up per rep (the two runs were minutes apart at most), median.
                case[f"{tool}_speedup_all"] = [
                    r2["psps"] / r1["psps"] for r1, r2 in zip(runs[(tool, 1)], runs[(tool, 2)])]
                case[f"{tool}_speedup"] = statistics.median(case[f"{tool}_speedup_all"])
            for threads in (1, 2):
                ours, peer = runs[("runout", threads)], runs[("lammps", threads)]
                case[f"runout_psps_{threads}"] = statistics.median(r["psps"] for r in ours)
                case[f"lammps_psps_{threads}"] = statistics.median(r["psps"] for r in peer)
                case[f"runout_all_{threads}"] = [r["psps"] for r in ours]
                case[f"runout_phase_seconds_{threads}"] = {  # medians [s]
                    k: statistics.median(r["phases"][k] for r in ours) for k in ours[0]["phases"]}
                case[f"lammps_all_{threads}"] = [r["psps"] for r in peer]
                # Peak resident set (code pages of mapped files included) and anonymous
                # memory at the end (heap and stacks: the kernel's arrays, which keep their
                # capacity), each less its value before the data file is read.
                case[f"bytes_per_particle_{threads}"] = statistics.median(
                    (r["peak_bytes"] - r["baseline_bytes"]) / n for r in ours)
                case[f"anon_bytes_per_particle_{threads}"] = statistics.median(
                    (r["anon_bytes"] - r["baseline_anon_bytes"]) / n for r in ours)
                if threads == 1:  # (result files up to run 41 also have bytes_per_particle, the 1-thread copy)
                    case["raw_bytes_per_particle"] = statistics.median(r["peak_bytes"] / n for r in ours)
            f_ours = run_runout(a.data, n, law, a.front_steps, 2)
            f_peer = run_lammps(a.data, n, law, a.front_steps, 2)
            case["front_runout_m"] = f_ours["max_x_end"] - f_ours["max_x_start"]
            case["front_lammps_m"] = f_peer["max_x_end"] - f_peer["max_x_start"]
            results["cases"].append(case)
            print(json.dumps(case), flush=True)
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(results, indent=1))

    print(f"\n{results['date']}, {results['cpu']}, {results['nproc']} cores; "
          f"medians of {a.reps} interleaved runs of {a.steps} steps (1->2: median of the per-rep "
          f"ratios); front after {a.front_steps} steps\n")
    print("| N | law | runout 1T | LAMMPS 1 rank | ratio | runout 2T | LAMMPS 2 ranks | ratio | "
          "runout 1->2 (LAMMPS) | B/particle 1T, 2T (anon 1T, 2T) | front runout | front LAMMPS | diff |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for c in results["cases"]:
        r1 = c["runout_psps_1"] / c["lammps_psps_1"]
        r2 = c["runout_psps_2"] / c["lammps_psps_2"]
        sp = c["runout_speedup"]
        df = (c["front_runout_m"] - c["front_lammps_m"]) / c["front_lammps_m"] * 100
        print(f"| {c['particles']} | {c['law']} | {c['runout_psps_1']:.3g} | {c['lammps_psps_1']:.3g} | "
              f"{r1:.2f} | {c['runout_psps_2']:.3g} | {c['lammps_psps_2']:.3g} | {r2:.2f} | {sp:.2f} "
              f"({c['lammps_speedup']:.2f}) | "
              f"{c['bytes_per_particle_1']:.0f}, {c['bytes_per_particle_2']:.0f} "
              f"({c['anon_bytes_per_particle_1']:.0f}, {c['anon_bytes_per_particle_2']:.0f}) | "
              f"{c['front_runout_m']:.3f} | {c['front_lammps_m']:.3f} | "
              f"{df:+.2f} % |")
    for c in results["cases"]:
        if c["core_to_core_ns"] and c["core_to_core_ns"][0][0] is not None:
            print(f"- {c['particles']} {c['law']}, per rep: core-to-core round trip before/after "
                  f"[ns], runout 1->2: " + "; ".join(
                      f"{lat[0]:.0f}/{lat[1]:.0f} {sp:.2f}"
                      for lat, sp in zip(c["core_to_core_ns"], c["runout_speedup_all"])))
        if c.get("pinned_cpus"):
            print(f"- {c['particles']} {c['law']}, 1 thread pinned: " + ", ".join(
                f"CPU {k} {c[f'runout_psps_1_cpu{k}']:.3g} (2T/this {c[f'runout_speedup_vs_cpu{k}']:.2f})"
                for k in c["pinned_cpus"]))
        if c.get("twin_cpus"):
            print(f"- {c['particles']} {c['law']}, two 1-thread jobs at once on CPUs "
                  f"{c['twin_cpus']}: {c['twins_ceiling']:.2f} x one job (runout 1->2 "
                  f"{c['runout_speedup']:.2f}, LAMMPS {c['lammps_speedup']:.2f}); "
                  f"runout 2T = {c['runout_2_of_twins']:.2f} of the two jobs")


if __name__ == "__main__":
    main()
