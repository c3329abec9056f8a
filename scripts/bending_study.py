#!/usr/bin/python3
"""Membrane thickness with and without plate bending in the FEM membrane: the tables and figure of
docs/boundary_studies.md ("Plate bending in the FEM membrane").

    /usr/bin/python3 scripts/bending_study.py DIR [--thicknesses 0.3e-3,0.6e-3,1.0e-3] [--window 0.02,0.06]
        [--at 0.06] [--figure PNG]

DIR holds, per thickness T, two `flexmem compare --seeds` folders on the same consolidated specimens:
DIR/tT/ (ball and FEM membranes, `membrane.thickness=T`) and DIR/tT-bending/ (FEM membrane with
`membrane.bending=true`, its seed-<n>/consolidated/ copied from DIR/tT/). Per thickness: the mean q over the
window (trapezoid on a 0.2 % grid) of the ball membrane, the FEM membrane and the FEM membrane with bending,
mean +- standard error over the seeds (sample standard deviation / sqrt(n)), and the differences paired by seed;
q, eps_v and barrelling at --at; the measured / applied sigma_3 at the start of shear; the runs' wall time
(compare.csv). Then each variant's thickness effect (T - the first T, paired by seed). Only seeds with all three
runs sheared to the window's end and --at enter. Plain-text (Markdown) tables.
"""
import argparse
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paired_ensembles import run_measures, seed_numbers, shear_columns, text  # noqa: E402

VARIANTS = [("ball", "", "ball"), ("FEM", "", "fem"), ("FEM + bending", "-bending", "fem")]  # label, folder suffix, boundary


def wall_seconds(folder, seed, boundary):
    path = os.path.join(folder, f"seed-{seed}", "compare.csv")
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["boundary"] == boundary:
                return float(r["wall_seconds"])
    return float("nan")


def window_mean(folder, seed, boundary, column, window):
    """Trapezoid mean of a history column (kPa) on a 0.2 % grid over the window, as paired_ensembles.py does for q."""
    h = shear_columns(os.path.join(folder, f"seed-{seed}", boundary, "history.csv"))
    grid = np.linspace(window[0], window[1], int(round((window[1] - window[0]) / 0.002)) + 1)
    v = np.interp(grid, h["axial_strain"], h[column]) * 1e-3
    return float(np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(grid)) / (window[1] - window[0]))


def collect(root, thickness, strains, window):
    """Per variant, per seed: the run's measures (only seeds where every variant has its run)."""
    runs = {}
    seeds = None
    for label, suffix, boundary in VARIANTS:
        folder = os.path.join(root, f"t{thickness}{suffix}")
        if not os.path.isdir(folder):
            sys.exit(f"bending_study: no folder {folder}")
        per_seed = {}
        for s in seed_numbers(folder):
            m = run_measures(folder, s, boundary, strains, window)
            if m is not None:
                m["wall"] = wall_seconds(folder, s, boundary)
                m["window_q_measured"] = window_mean(folder, s, boundary, "q_measured_Pa", window)
                per_seed[s] = m
        runs[label] = per_seed
        seeds = set(per_seed) if seeds is None else seeds & set(per_seed)
    return sorted(seeds), runs


def window_table(title, data, thicknesses, labels, key):
    """One row per thickness: each variant's window mean and the differences paired by seed."""
    pairs = [("FEM + bending", "FEM", "bending − FEM"), ("ball", "FEM", "ball − FEM"), ("ball", "FEM + bending", "ball − (FEM + bending)")]
    print(title + "\n")
    print("| t (mm) | seeds | " + " | ".join(labels) + " | " + " | ".join(name for _, _, name in pairs) + " |")
    print("| --- " * (2 + len(labels) + len(pairs)) + "|")
    for t in thicknesses:
        seeds, runs = data[t]
        w = {k: [runs[k][s][key] for s in seeds] for k in labels}
        cells = [text([x - y for x, y in zip(w[a], w[b])], 2) for a, b, _ in pairs]
        cells[0] = f"**{cells[0]}**"
        print(f"| {1e3 * float(t):.1f} | {len(seeds)} | " + " | ".join(text(w[k], 2) for k in labels) + " | " + " | ".join(cells) + " |")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("root")
    p.add_argument("--thicknesses", default="0.3e-3,0.6e-3,1.0e-3")
    p.add_argument("--window", default="0.02,0.06")
    p.add_argument("--at", type=float, default=0.06)
    p.add_argument("--figure", help="PNG: mean q against eps_a with +-1 standard error bands, one panel per thickness")
    args = p.parse_args()
    thicknesses = args.thicknesses.split(",")
    window = [float(x) for x in args.window.split(",")]
    strains = [args.at]
    data = {t: collect(args.root, t, strains, window) for t in thicknesses}
    labels = [v[0] for v in VARIANTS]

    window_table(f"### Mean q over {100 * window[0]:g}–{100 * window[1]:g} % (kPa)", data, thicknesses, labels, "window_q")
    window_table("\n### Mean q on the measured sigma_3 over the same window (kPa)", data, thicknesses, labels,
                 "window_q_measured")

    print(f"\n### At {100 * args.at:g} % axial strain, and at the start of shear\n")
    print("| t (mm) | variant | q (kPa) | eps_v, Eq. 28 (%) | barrelling (%) | peak q (kPa) | measured / applied sigma_3 at start | wall time per run (s) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for t in thicknesses:
        seeds, runs = data[t]
        for k in labels:
            r = [runs[k][s] for s in seeds]
            print(f"| {1e3 * float(t):.1f} | {k} | {text([x['q_Pa'][0] for x in r], 1)} | {text([x['volumetric_strain'][0] for x in r], 2)} | "
                  f"{text([x['barrelling'][0] for x in r], 2)} | {text([x['peak_q'] for x in r], 1)} | "
                  f"{text([x['start_sigma3_ratio'] for x in r], 3)} | {np.mean([x['wall'] for x in r]):.0f} |")
        a, b = [runs["FEM"][s] for s in seeds], [runs["FEM + bending"][s] for s in seeds]
        diff = lambda f: [f(y) - f(x) for x, y in zip(a, b)]
        print(f"| {1e3 * float(t):.1f} | **bending − FEM** (paired) | {text(diff(lambda x: x['q_Pa'][0]), 1)} | "
              f"{text(diff(lambda x: x['volumetric_strain'][0]), 2)} | {text(diff(lambda x: x['barrelling'][0]), 2)} | "
              f"{text(diff(lambda x: x['peak_q']), 1)} | {text(diff(lambda x: x['start_sigma3_ratio']), 3)} | "
              f"{np.mean([y['wall'] / x['wall'] for x, y in zip(a, b)]):.2f} x |")

    first = thicknesses[0]
    print(f"\n### Thickness effect: mean q over the window at t − at t = {1e3 * float(first):.1f} mm (kPa, paired by seed)\n")
    print("| t (mm) | " + " | ".join(labels) + " |")
    print("| --- " * (1 + len(labels)) + "|")
    for t in thicknesses[1:]:
        s0, r0 = data[first]
        s1, r1 = data[t]
        seeds = sorted(set(s0) & set(s1))
        cells = [text([r1[k][s]["window_q"] - r0[k][s]["window_q"] for s in seeds], 2) for k in labels]
        print(f"| {1e3 * float(t):.1f} | " + " | ".join(cells) + " |")

    if args.figure:
        draw(args.root, thicknesses, data, args.figure)


def draw(root, thicknesses, data, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from paired_ensembles import shear_columns

    fig, axes = plt.subplots(1, len(thicknesses), figsize=(4.2 * len(thicknesses), 3.6), sharey=True)
    axes = np.atleast_1d(axes)
    for ax, t in zip(axes, thicknesses):
        seeds, _ = data[t]
        for (label, suffix, boundary), colour in zip(VARIANTS, ["tab:blue", "tab:orange", "tab:red"]):
            grid = None
            curves = []
            for s in seeds:
                h = shear_columns(os.path.join(root, f"t{t}{suffix}", f"seed-{s}", boundary, "history.csv"))
                if grid is None:
                    grid = np.linspace(0.0, h["axial_strain"][-1], 151)
                curves.append(np.interp(grid, h["axial_strain"], h["q_Pa"]) * 1e-3)
            c = np.array(curves)
            m = c.mean(axis=0)
            se = c.std(axis=0, ddof=1) / np.sqrt(len(c))
            ax.plot(100 * grid, m, color=colour, label=label)
            ax.fill_between(100 * grid, m - se, m + se, color=colour, alpha=0.25, linewidth=0)
        ax.set_title(f"t = {1e3 * float(t):.1f} mm ({len(seeds)} seeds)")
        ax.set_xlabel("axial strain (%)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("q (kPa), mean ± 1 SE")
    axes[0].legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"\nfigure: {path}")


if __name__ == "__main__":
    main()
