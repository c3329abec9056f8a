#!/usr/bin/python3
"""Radial displacement profiles of the clamped-pressure case against thin-shell theory.

usage: plot_clamped_profile.py PROFILE.csv OUT.png
PROFILE.csv has columns model, z_m, radial_displacement_m, shell_theory_m (one block per model),
as written by `flexmem report`. The PNG is written to a temporary name and renamed.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__)
    with open(argv[0], newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "shell_theory_m" not in rows[0]:
        sys.exit(f"plot_clamped_profile: {argv[0]} has no shell_theory_m column")
    models = []
    for r in rows:
        if r["model"] not in models:
            models.append(r["model"])
    fig, ax = plt.subplots(figsize=(6, 4))
    first = [r for r in rows if r["model"] == models[0]]
    ax.plot([1e3 * float(r["z_m"]) for r in first], [1e6 * float(r["shell_theory_m"]) for r in first], "k-",
            lw=2, label="thin-shell theory")
    for m, style in zip(models, ("o", "s", "^", "v")):
        sel = [r for r in rows if r["model"] == m]
        ax.plot([1e3 * float(r["z_m"]) for r in sel], [1e6 * float(r["radial_displacement_m"]) for r in sel],
                style, ms=3, mfc="none", label=m)
    ax.set_xlabel("height above the bottom clamp (mm)")
    ax.set_ylabel("radial displacement (µm)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    tmp = argv[1] + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, argv[1])


if __name__ == "__main__":
    main(sys.argv[1:])
