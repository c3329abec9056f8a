#!/usr/bin/python3
"""Where along the height a membrane pushes the specimen axially: the z components of the snapshot field
membrane/contact_force (the membrane's contact force on the specimen, per node), summed in height bins.

    /usr/bin/python3 scripts/membrane_axial_profile.py RUN_DIR[:LABEL] ... [--snapshot K] [--bins 16] [--end-rows 3]
        [--figure PATH]

Each RUN_DIR is a `flexmem triaxial` (or compare boundary) output folder with triaxial.h5 from a version that writes
membrane/contact_force. Per run: the snapshot's axial strain, the sums over the nodes above and below mid-height
(the history's membrane_axial_force_upper_N / _lower_N at that step) and, per bin of the platen-to-platen height, the
summed z force (N, + up) and the summed outward radial force; and the z force on each of the --end-rows rows of the
mesh (nodes of one installed height, /membrane/reference) nearest each platen that touch the specimen. --figure draws the z force per bin against the height
(0 = bottom platen, 1 = top platen), one curve per run. Markdown on stdout. Needs Debian's python3 with h5py/numpy.
"""
import argparse
import os
import sys

import h5py
import numpy as np


def profile(run_dir, snapshot, bins):
    path = os.path.join(run_dir, "triaxial.h5")
    if not os.path.exists(path):
        sys.exit(f"membrane_axial_profile: {path} not found")
    with h5py.File(path, "r") as f:
        g = f"snapshots/{snapshot:04d}"
        if g not in f:
            sys.exit(f"membrane_axial_profile: {path} has no snapshot {snapshot}")
        if f"{g}/membrane/contact_force" not in f:
            sys.exit(f"membrane_axial_profile: {path}: no {g}/membrane/contact_force (no membrane, or a version before it)")
        x = f[f"{g}/membrane/position"][()]
        force = f[f"{g}/membrane/contact_force"][()]
        strain = float(f[g].attrs["axial_strain"])
        p = f[f"{g}/particles/position"][()]
        r = f[f"{g}/particles/radius"][()]
        reference = f["membrane/reference"][()]
    bottom, top = float(np.min(p[:, 2] - r)), float(np.max(p[:, 2] + r))  # the platens touch the extreme particles
    mid = 0.5 * (bottom + top)
    upper, lower = float(force[x[:, 2] >= mid, 2].sum()), float(force[x[:, 2] < mid, 2].sum())
    edges = np.linspace(bottom, top, bins + 1)
    radial = np.hypot(x[:, 0], x[:, 1])
    outward = -(force[:, 0] * x[:, 0] + force[:, 1] * x[:, 1]) / np.where(radial > 0, radial, 1.0)  # the specimen pushed outward +
    inside = (x[:, 2] >= bottom) & (x[:, 2] <= top)
    k = np.clip(np.searchsorted(edges, x[inside, 2]) - 1, 0, bins - 1)
    fz = np.bincount(k, weights=force[inside, 2], minlength=bins)
    fr = np.bincount(k, weights=outward[inside], minlength=bins)
    levels = np.round(reference[:, 2], 9)  # mesh rows: nodes installed at one height
    rows = []
    for level in np.unique(levels):
        m = levels == level
        if np.any(force[m] != 0.0):  # rows with a contact (the clamped bands have none)
            rows.append((float(x[m, 2].mean()), float(force[m, 2].sum())))
    return strain, upper, lower, 0.5 * (edges[1:] + edges[:-1]), fz, fr, bottom, top, rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR[:LABEL]")
    ap.add_argument("--snapshot", type=int, default=1)
    ap.add_argument("--bins", type=int, default=16)
    ap.add_argument("--end-rows", type=int, default=3)
    ap.add_argument("--figure")
    a = ap.parse_args()
    if a.bins < 2:
        sys.exit(f"membrane_axial_profile: --bins {a.bins}: give at least 2")
    results = []
    for spec in a.runs:
        run_dir, _, label = spec.partition(":")
        results.append((label or run_dir, profile(run_dir, a.snapshot, a.bins)))
    print("| run | axial strain | z force on the upper half (N) | on the lower half (N) |")
    print("| --- | --- | --- | --- |")
    for label, (strain, upper, lower, *_rest) in results:
        print(f"| {label} | {100 * strain:.2f} % | {upper:+.2f} | {lower:+.2f} |")
    print()
    print("| height (bottom 0, top 1) | " + " | ".join(f"{label}: z / radial force (N)" for label, _ in results) + " |")
    print("| --- |" + " --- |" * len(results))
    for b in range(a.bins):
        cells = []
        for _, (_, _, _, z, fz, fr, bottom, top, _) in results:
            cells.append(f"{fz[b]:+.2f} / {fr[b]:.1f}")
        _, (_, _, _, z, _, _, bottom, top, _) = results[0]
        print(f"| {(z[b] - bottom) / (top - bottom):.3f} | " + " | ".join(cells) + " |")
    if a.end_rows > 0:
        print()
        print("| run | mesh row (distance from its platen, mm) | z force on the row (N) |")
        print("| --- | --- | --- |")
        for label, (_, _, _, _, _, _, bottom, top, rows) in results:
            n = min(a.end_rows, len(rows) // 2)
            for z, fz in rows[::-1][:n]:
                print(f"| {label} | top − {1e3 * (top - z):.2f} | {fz:+.2f} |")
            for z, fz in rows[:n]:
                print(f"| {label} | bottom + {1e3 * (z - bottom):.2f} | {fz:+.2f} |")
    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(5.2, 4.6))
        for label, (strain, _, _, z, fz, _, bottom, top, _) in results:
            ax.plot(fz, (z - bottom) / (top - bottom), marker="o", ms=3, label=f"{label} ({100 * strain:.1f} %)")
        ax.axvline(0.0, color="0.5", lw=0.8)
        ax.axhline(0.5, color="0.5", lw=0.8, ls=":")
        ax.set_xlabel(f"membrane's axial (z) force on the specimen per bin (N, + up; {a.bins} bins)")
        ax.set_ylabel("height, bottom platen 0 to top platen 1")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.figure, dpi=110)


if __name__ == "__main__":
    main()
