#!/usr/bin/python3
"""Two `flexmem compare --seeds` ensembles that differ in one setting, compared seed by seed.

    /usr/bin/python3 scripts/paired_ensembles.py A_DIR B_DIR [--labels A,B] [--at 0.002,0.01,0.02,0.04,0.06]
        [--boundaries rigid,ball,fem] [--rigid-from DIR] [--window 0.02,0.06]

A_DIR and B_DIR are --out folders of `flexmem compare CASE --seeds ...` (DIR/seed-<n>/<boundary>/history.csv,
DIR/seed-<n>/consolidated/history.csv) over the same seeds. Each run's shearing rows are read and linearly
interpolated at the --at axial strains. Per boundary: the mean +- standard error (sample standard deviation /
sqrt(n)) over the seeds of q, eps_v (Eq. 28 and Voronoi volumes), the barrelling and the anisotropy a in each
ensemble, and B - A paired by seed (same seed, same packing generator); the peak q, its axial strain, the largest
barrelling and its growth from the first shearing row, and the porosity at the end of consolidation. Then for each
membrane the gap to the rigid wall (membrane - rigid, same seed) in A and in B and its change B - A. Only seeds
present in both ensembles with every boundary sheared to the last --at strain enter. --rigid-from DIR takes the
rigid-wall runs of both ensembles from DIR (for ensembles that vary only the membrane, run with --boundaries ball,fem
on the same consolidated specimens as DIR's). Plain-text (Markdown) tables.
"""
import argparse
import csv
import os
import sys

import numpy as np

# history column, scale to the unit shown, unit, digits
QUANTITIES = [
    ("q_Pa", 1e-3, "q (kPa)", 1),
    ("q_measured_Pa", 1e-3, "q on the measured sigma_3 (kPa)", 1),
    ("volumetric_strain", 100.0, "eps_v, Eq. 28 (%)", 2),
    ("volumetric_strain_voronoi", 100.0, "eps_v, Voronoi (%)", 2),
    ("barrelling", 100.0, "barrelling (%)", 2),
    ("anisotropy_a", 1.0, "anisotropy a", 3),
]


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def shear_columns(path):
    rows = [r for r in read_rows(path) if r["stage"] in ("shear", "done")]
    if not rows:
        return None
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "stage"}


def mean_se(values):
    v = np.asarray(values, dtype=float)
    return float(v.mean()), (float(v.std(ddof=1) / np.sqrt(len(v))) if len(v) > 1 else float("nan"))


def text(values, digits):
    m, se = mean_se(values)
    out = f"{m:+.{digits}f} ± {se:.{digits}f}" if np.isfinite(se) else f"{m:+.{digits}f}"
    return out.replace("-", "−")  # the minus sign of the docs' tables


def seed_numbers(folder):
    out = []
    for name in os.listdir(folder):
        if name.startswith("seed-") and name[5:].isdigit():
            out.append(int(name[5:]))
    return sorted(out)


def run_measures(folder, seed, boundary, strains, window=None):
    """Interpolated quantities and the per-run measures, or None when the run is missing or too short."""
    path = os.path.join(folder, f"seed-{seed}", boundary, "history.csv")
    if not os.path.exists(path):
        return None
    h = shear_columns(path)
    if h is None or h["axial_strain"][-1] < strains[-1] - 1e-9:
        return None
    e = h["axial_strain"]
    out = {name: np.array([np.interp(s, e, h[name]) * scale for s in strains]) for name, scale, _, _ in QUANTITIES}
    k = int(np.argmax(h["q_Pa"]))
    out["peak_q"] = h["q_Pa"][k] * 1e-3
    out["peak_strain"] = e[k] * 100.0
    out["max_barrelling"] = h["barrelling"].max() * 100.0
    out["barrelling_growth"] = (h["barrelling"][-1] - h["barrelling"][0]) * 100.0
    out["start_sigma3_ratio"] = h["sigma3_measured_Pa"][0] / h["sigma3_applied_Pa"][0]
    consolidated = read_rows(os.path.join(folder, f"seed-{seed}", "consolidated", "history.csv"))[-1]
    out["consolidated_porosity"] = float(consolidated["porosity"])
    out["voronoi_gap"] = float(np.max(np.abs(h["volumetric_strain_voronoi"] - h["volumetric_strain"])))
    if window is not None:  # trapezoid mean of q on a 0.2 % grid over the window
        grid = np.linspace(window[0], window[1], int(round((window[1] - window[0]) / 0.002)) + 1)
        q = np.interp(grid, e, h["q_Pa"]) * 1e-3
        out["window_q"] = float(np.sum(0.5 * (q[1:] + q[:-1]) * np.diff(grid)) / (window[1] - window[0]))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--labels", default="A,B")
    p.add_argument("--at", default="0.002,0.01,0.02,0.04,0.06")
    p.add_argument("--boundaries", default="rigid,ball,fem")
    p.add_argument("--rigid-from", help="folder whose rigid-wall runs both ensembles use")
    p.add_argument("--window", help="FROM,TO: also the mean q over this axial-strain window (trapezoid on a 0.2 %% grid)")
    args = p.parse_args()
    la, lb = args.labels.split(",")
    strains = [float(s) for s in args.at.split(",")]
    window = [float(s) for s in args.window.split(",")] if args.window else None
    if window is not None and not (len(window) == 2 and 0.0 <= window[0] < window[1]):
        sys.exit(f"paired_ensembles: --window {args.window}: give FROM,TO with 0 <= FROM < TO")
    if window is not None:
        strains = sorted(set(strains) | {window[1]})  # every run must reach the window's end
    boundaries = args.boundaries.split(",")
    seeds = [s for s in seed_numbers(args.a) if s in seed_numbers(args.b)]
    data = {}
    for s in seeds:
        runs = {(arm, b): run_measures(args.rigid_from if (b == "rigid" and args.rigid_from) else folder, s, b, strains, window)
                for arm, folder in ((la, args.a), (lb, args.b)) for b in boundaries}
        if all(r is not None for r in runs.values()):
            data[s] = runs
    if not data:
        sys.exit("paired_ensembles: no seed has every boundary sheared far enough in both ensembles")
    used = sorted(data)
    print(f"seeds {', '.join(map(str, used))} ({len(used)}); {la} = {args.a}, {lb} = {args.b}")
    gap = max(data[s][k]["voronoi_gap"] for s in used for k in data[s])
    print(f"largest |eps_v Voronoi - eps_v Eq. 28| over all shearing rows: {gap:.3g}\n")

    def column(arm, b, key, i=None):
        return np.array([data[s][(arm, b)][key] if i is None else data[s][(arm, b)][key][i] for s in used])

    for name, _, unit, digits in QUANTITIES:
        print(f"### {unit}: {la} / {lb} / {lb} − {la} (paired)\n")
        print("| eps_a | " + " | ".join(boundaries) + " |")
        print("| --- |" + " --- |" * len(boundaries))
        for i, e in enumerate(strains):
            cells = []
            for b in boundaries:
                va, vb = column(la, b, name, i), column(lb, b, name, i)
                cells.append(f"{text(va, digits)} / {text(vb, digits)} / **{text(vb - va, digits)}**")
            print(f"| {100 * e:g} % | " + " | ".join(cells) + " |")
        print()

    if window is not None:
        print(f"### mean q over {100 * window[0]:g}–{100 * window[1]:g} % (kPa): {la} / {lb} / {lb} − {la} (paired)\n")
        print("| " + " | ".join(boundaries) + " |")
        print("|" + " --- |" * len(boundaries))
        cells = []
        for b in boundaries:
            va, vb = column(la, b, "window_q"), column(lb, b, "window_q")
            cells.append(f"{text(va, 2)} / {text(vb, 2)} / **{text(vb - va, 2)}**")
        print("| " + " | ".join(cells) + " |\n")

    print(f"### per run: {la} / {lb} / {lb} − {la} (paired)\n")
    print("| boundary | peak q (kPa) | eps_a at peak (%) | max barrelling (%) | barrelling growth in shear (%) | measured / applied sigma_3 at start | consolidated porosity |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for b in boundaries:
        cells = []
        for key, digits in (("peak_q", 1), ("peak_strain", 1), ("max_barrelling", 2), ("barrelling_growth", 2),
                            ("start_sigma3_ratio", 3), ("consolidated_porosity", 4)):
            va, vb = column(la, b, key), column(lb, b, key)
            cells.append(f"{text(va, digits)} / {text(vb, digits)} / **{text(vb - va, digits)}**")
        print(f"| {b} | " + " | ".join(cells) + " |")
    print()

    if "rigid" in boundaries:
        for name, _, unit, digits in [QUANTITIES[0], QUANTITIES[1], QUANTITIES[2], QUANTITIES[5]]:
            print(f"### {unit}, membrane − rigid (same seed): {la} / {lb} / change {lb} − {la}\n")
            membranes = [b for b in boundaries if b != "rigid"]
            print("| eps_a | " + " | ".join(f"{m} − rigid" for m in membranes) + " |")
            print("| --- |" + " --- |" * len(membranes))
            rows = [(f"{100 * e:g} %", i) for i, e in enumerate(strains)] + [("peak", None)]
            for label, i in rows:
                cells = []
                for m in membranes:
                    key = name if i is not None else ("peak_q" if name == "q_Pa" else None)
                    if key is None:
                        cells.append("")
                        continue
                    ga = column(la, m, key, i) - column(la, "rigid", key, i)
                    gb = column(lb, m, key, i) - column(lb, "rigid", key, i)
                    cells.append(f"{text(ga, digits)} / {text(gb, digits)} / **{text(gb - ga, digits)}**")
                if any(cells):
                    print(f"| {label} | " + " | ".join(cells) + " |")
            print()


if __name__ == "__main__":
    main()
