#!/usr/bin/env python3
"""Ensemble statistics of a `runout study` that varies run.seed (docs/speed-vs-error.md).

A single DEM run is one realisation of a random packing; `runout study` compares single
runs. When the study also varies `run.seed`, this script groups the variants by their other
settings (the label without `seed=N`) and prints, per group and output, the number of runs,
the mean, the sample standard deviation and the range (wall time: the median and the range), read from the study's own files:
study.csv for the marker and front columns and wall_s, and each variant's envelopes.csv for
the deposited bulk area beyond the source toe (sum of deposit_depth_m x bin width over the
stations >= the toe, m^2 per metre of width).

usage: bench/study_seed_spread.py STUDY_DIR [--toe-m 330] [--markdown]
"""
import argparse
import csv
import json
import re
import statistics
from pathlib import Path

COLUMNS = [("nala_deposit_mean_m", "nala depth [m]"), ("village_arrival_s", "village arrival [s]"),
           ("road_arrival_s", "road arrival [s]"), ("nala_arrival_s", "nala arrival [s]"),
           ("front_station_m", "front [m]"), ("wall_s", "wall [s]")]


def deposited_area_m2(envelopes: Path, toe_m: float) -> float:
    rows = [r for r in csv.reader(l for l in envelopes.open() if not l.startswith("#"))][1:]
    station = [float(r[0]) for r in rows]
    depth = [float(r[4]) for r in rows]
    width = station[1] - station[0]  # bins are uniform (docs/outputs.md)
    return sum(d for s, d in zip(station, depth) if s >= toe_m) * width


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study_dir", type=Path)
    ap.add_argument("--toe-m", type=float, default=330.0, help="source toe station [m]")
    ap.add_argument("--markdown", action="store_true", help="one markdown table row per group")
    a = ap.parse_args()
    study = json.loads((a.study_dir / "study.json").read_text())
    folders = {v["variant"]: v["folder"] for v in study["variants"]}
    lines = (a.study_dir / "study.csv").read_text().splitlines()
    rows = list(csv.DictReader(l for l in lines if not l.startswith("#")))
    groups: dict[str, list[dict]] = {}
    for r in rows:
        if r["finished"] != "1":
            continue
        key = re.sub(r"\s*\bseed=\d+", "", r["label"]).strip()
        folder = Path(folders[int(r["variant"])])
        if not folder.is_absolute():
            folder = a.study_dir / folder
        r["area"] = deposited_area_m2(folder / r["transect"] / "envelopes.csv", a.toe_m)
        groups.setdefault(key, []).append(r)

    def stats(vals, median=False):
        vals = [v for v in vals if v == v]  # drop NaN (never arrived)
        if not vals:
            return "-"
        if median:  # wall times on a shared machine: the median is what to read
            return f"median {statistics.median(vals):.1f} ({min(vals):.1f}-{max(vals):.1f})"
        sd = statistics.stdev(vals) if len(vals) > 1 else float("nan")
        return f"{statistics.mean(vals):.2f} ± {sd:.2f} ({min(vals):.2f}-{max(vals):.2f})"  # mean ± sd (range)

    def num(s):
        return float(s) if s not in ("", None) else float("nan")

    cols = COLUMNS + [("area", f"deposited area beyond {a.toe_m:g} m [m^2/m]")]
    if a.markdown:
        print("| group | runs | " + " | ".join(t for _, t in cols) + " |")
        print("|---|---:|" + "---|" * len(cols))
    for key, rs in groups.items():
        cells = [stats([num(r[c]) if c != "area" else r[c] for r in rs], c == "wall_s") for c, _ in cols]
        if a.markdown:
            print(f"| {key} | {len(rs)} | " + " | ".join(cells) + " |")
        else:
            print(f"{key}: {len(rs)} runs")
            for (c, title), cell in zip(cols, cells):
                print(f"  {title}: {cell}")


if __name__ == "__main__":
    main()
