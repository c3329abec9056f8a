#!/usr/bin/python3
"""Figures of a flexmem ensemble (compare --seeds, or the final rule of a sweep).

    /usr/bin/python3 scripts/plot_ensemble.py DIR [--title TEXT]
      ensemble_q.png, ensemble_volumetric_strain.png, ensemble_volumetric_strain_voronoi.png,
      ensemble_core_porosity_voronoi.png, ensemble_barrelling.png, ensemble_anisotropy_a.png, ensemble_q_mid_height.png
          mean of each group (boundary or swept value) vs axial strain, +-1 standard error band
      ensemble_differences.png
          differences between groups, paired by seed, +-1 standard error band (one panel per quantity)

Inputs: DIR/ensemble.csv and DIR/ensemble_differences.csv (written by flexmem). --title names the
ensemble in every figure's title (the report: the study). A quantity with no finite value (the
Voronoi core porosity of a specimen too small for a core region) is drawn as an empty panel that
says so. Needs Debian's python3 with numpy and matplotlib.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_triaxial import save  # noqa: E402  (a figure appears whole or not at all)

QUANTITIES = [
    ("q", "_Pa", "deviator stress q (kPa)", 1e-3),
    ("volumetric_strain", "", "volumetric strain, Eq. 28 volume (%, compression +)", 100.0),
    ("volumetric_strain_voronoi", "", "volumetric strain, Voronoi volume (%, compression +)", 100.0),
    ("core_porosity_voronoi", "", "core-region porosity (Voronoi)", 1.0),
    ("barrelling", "", "barrelling: largest radius / mean end radius - 1 (%)", 100.0),
    ("anisotropy_a", "", "anisotropy degree a (Eq. 42)", 1.0),
    ("q_mid_height", "_Pa", "q at mid-height (kPa)\n(platen forces less the boundary's axial push)", 1e-3),
]


def read_curves(path, label_column):
    if not os.path.exists(path):
        sys.exit(f"plot_ensemble: {path} not found")
    curves = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            curves.setdefault(row[label_column], []).append(row)
    out = {}
    for label, rows in curves.items():
        out[label] = {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != label_column}
    return out


def band(a, x, mean, se, label):
    """Draws mean with a +-se band; returns whether any value was finite."""
    if not np.any(np.isfinite(mean)):
        return False
    line, = a.plot(x, mean, label=label)
    if np.any(np.isfinite(se)):
        a.fill_between(x, mean - se, mean + se, color=line.get_color(), alpha=0.25, linewidth=0)
    return True


def no_values(a):
    a.text(0.5, 0.5, "no finite values", transform=a.transAxes, ha="center", va="center", color="0.4")


def main():
    args = sys.argv[1:]
    title = ""
    if len(args) == 3 and args[1] == "--title":
        title = args[2] + ": "
        args = args[:1]
    if len(args) != 1:
        sys.exit(__doc__)
    out_dir = args[0]
    groups = read_curves(os.path.join(out_dir, "ensemble.csv"), "group")
    diffs = read_curves(os.path.join(out_dir, "ensemble_differences.csv"), "pair")
    written = []
    for name, unit, ylabel, scale in QUANTITIES:
        fig, a = plt.subplots(figsize=(6, 4))
        drawn = False
        for label, c in groups.items():
            runs = int(c["runs"][0])
            drawn |= band(a, 100 * c["axial_strain"], scale * c[name + "_mean" + unit], scale * c[name + "_se" + unit],
                          f"{label} ({runs} runs)")
        a.set_xlabel("axial strain (%)")
        a.set_ylabel(ylabel)
        a.set_title(title + "mean +- 1 standard error", fontsize=9)
        if drawn:
            a.legend()
        else:
            no_values(a)
        a.grid(alpha=0.3)
        written.append(save(fig, out_dir, f"ensemble_{name}.png"))
    if diffs:
        fig, axes = plt.subplots(2, 3, figsize=(13, 7))
        for (name, unit, ylabel, scale), a in zip(QUANTITIES, axes.flat):
            drawn = False
            for label, c in diffs.items():
                drawn |= band(a, 100 * c["axial_strain"], scale * c[name + "_diff_mean" + unit], scale * c[name + "_diff_se" + unit],
                              f"{label} ({int(c['runs'][0])} seeds)")
            if not drawn:
                no_values(a)
            a.axhline(0.0, color="k", lw=0.6)
            a.set_xlabel("axial strain (%)")
            a.set_title(ylabel, fontsize=8)
            a.set_ylabel("difference")
            a.grid(alpha=0.3)
        axes.flat[0].legend(fontsize=8)
        fig.suptitle(title + "differences between groups, paired by seed: mean +- 1 standard error", y=0.995)
        written.append(save(fig, out_dir, "ensemble_differences.png"))
    for w in written:
        print(w)


if __name__ == "__main__":
    main()
