#!/usr/bin/python3
"""Several `flexmem compare --seeds` ensembles side by side, one panel per boundary and quantity.

    /usr/bin/python3 scripts/plot_boundary_study.py OUT.png LABEL=DIR [LABEL=DIR ...]
        [--quantities q,barrelling] [--boundaries rigid,ball,fem] [--rigid LABEL=DIR] [--title TEXT]

Each DIR is the --out folder of one ensemble (its ensemble.csv: mean and standard error per boundary
on the common axial-strain grid). Rows: the quantities (columns of ensemble.csv without _mean/_se,
e.g. q, volumetric_strain, barrelling, anisotropy_a); columns: the boundaries; the panels of a row
share their y axis. Every ensemble is drawn as its mean with a +-1 standard error band,
labelled LABEL. --rigid draws that ensemble's rigid-wall curve (dashed, black) in every panel as a
reference, for studies that vary a membrane only. Needs Debian's python3 with numpy and matplotlib.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_triaxial import save  # noqa: E402  (a figure appears whole or not at all)

# column stem -> (unit suffix in ensemble.csv, axis label, scale)
LABELS = {
    "q": ("_Pa", "q (kPa)", 1e-3),
    "volumetric_strain": ("", "eps_v, Eq. 28 (%)", 100.0),
    "volumetric_strain_voronoi": ("", "eps_v, Voronoi (%)", 100.0),
    "core_porosity_voronoi": ("", "core porosity", 1.0),
    "barrelling": ("", "barrelling (%)", 100.0),
    "anisotropy_a": ("", "anisotropy a (Eq. 42)", 1.0),
}


def read_groups(path):
    if not os.path.exists(path):
        sys.exit(f"plot_boundary_study: {path} not found")
    groups = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            groups.setdefault(row["group"], []).append(row)
    return {g: {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "group"} for g, rows in groups.items()}


def labelled(text):
    if "=" not in text:
        sys.exit(f"plot_boundary_study: '{text}' is not LABEL=DIR")
    label, path = text.split("=", 1)
    return label, read_groups(os.path.join(path, "ensemble.csv"))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("out")
    p.add_argument("ensembles", nargs="+", help="LABEL=DIR")
    p.add_argument("--quantities", default="q,barrelling")
    p.add_argument("--boundaries", default="rigid,ball,fem")
    p.add_argument("--rigid", help="LABEL=DIR whose rigid-wall curve is drawn in every panel")
    p.add_argument("--title", default="")
    a = p.parse_args()
    quantities = a.quantities.split(",")
    for q in quantities:
        if q not in LABELS:
            sys.exit(f"plot_boundary_study: --quantities: '{q}' is not one of {', '.join(LABELS)}")
    boundaries = a.boundaries.split(",")
    ensembles = [labelled(e) for e in a.ensembles]
    reference = labelled(a.rigid) if a.rigid else None

    fig, axes = plt.subplots(len(quantities), len(boundaries), figsize=(3.6 * len(boundaries), 2.8 * len(quantities)),
                             squeeze=False, sharex=True, sharey="row")
    for i, q in enumerate(quantities):
        unit, ylabel, scale = LABELS[q]
        for j, b in enumerate(boundaries):
            ax = axes[i][j]
            for label, groups in ensembles:
                if b not in groups:
                    continue
                c = groups[b]
                x, m, se = 100 * c["axial_strain"], scale * c[q + "_mean" + unit], scale * c[q + "_se" + unit]
                line, = ax.plot(x, m, lw=1.2, label=f"{label} ({int(c['runs'][0])})")
                ax.fill_between(x, m - se, m + se, color=line.get_color(), alpha=0.25, linewidth=0)
            if reference and "rigid" in reference[1]:
                c = reference[1]["rigid"]
                ax.plot(100 * c["axial_strain"], scale * c[q + "_mean" + unit], "k--", lw=1.0, label=f"rigid, {reference[0]}")
            ax.set_title(f"{b}: {ylabel}", fontsize=9)
            ax.grid(alpha=0.3)
            if i == len(quantities) - 1:
                ax.set_xlabel("axial strain (%)")
            if i == 0 and j == 0:
                ax.legend(fontsize=7)
    fig.suptitle((a.title + ": " if a.title else "") + "mean +- 1 standard error over the seeds", fontsize=10)
    fig.tight_layout()
    print(save(fig, os.path.dirname(os.path.abspath(a.out)), os.path.basename(a.out)))


if __name__ == "__main__":
    main()
