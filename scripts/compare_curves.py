#!/usr/bin/python3
"""How far apart are the boundaries of `flexmem compare` runs, against the seed-to-seed spread?

    /usr/bin/python3 scripts/compare_curves.py COMPARE_DIR_SEED_A COMPARE_DIR_SEED_B [--pair ball,fem]

For each compare folder (one packing seed each, same case otherwise) and each pair of
boundaries, the root-mean-square and maximum difference of q and eps_v over the shearing curve
(interpolated on a common axial-strain grid); then the same between the two seeds for each
boundary: the yardstick the boundary differences are judged against. Plain text table.
"""
import argparse
import csv
import itertools
import os
import sys

import numpy as np


def shear_curve(run_dir):
    path = os.path.join(run_dir, "history.csv")
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["stage"] in ("shear", "done")]
    if not rows:
        sys.exit(f"compare_curves: {path} has no shearing rows")
    e = np.array([float(r["axial_strain"]) for r in rows])
    q = np.array([float(r["q_Pa"]) for r in rows])
    v = np.array([float(r["volumetric_strain"]) for r in rows])
    return e, q, v


def difference(a, b):
    """RMS and max |a - b| of q (kPa) and eps_v (%) on the common strain range."""
    top = min(a[0][-1], b[0][-1])
    grid = np.linspace(0.0, top, 200)
    out = []
    for k, scale in ((1, 1e-3), (2, 100.0)):
        d = scale * (np.interp(grid, a[0], a[k]) - np.interp(grid, b[0], b[k]))
        out += [float(np.sqrt(np.mean(d * d))), float(np.max(np.abs(d)))]
    return out, top


def boundaries(compare_dir):
    return [b for b in ("rigid", "ball", "fem") if os.path.exists(os.path.join(compare_dir, b, "history.csv"))]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dirs", nargs="+", help="flexmem compare output folders (one per seed)")
    args = p.parse_args()
    header = f"{'':46s} {'q rms':>8s} {'q max':>8s} {'ev rms':>8s} {'ev max':>8s}   (kPa, kPa, %, %)"
    print(header)
    for d in args.dirs:
        names = boundaries(d)
        curves = {b: shear_curve(os.path.join(d, b)) for b in names}
        for a, b in itertools.combinations(names, 2):
            (qr, qm, vr, vm), top = difference(curves[a], curves[b])
            print(f"{os.path.basename(os.path.normpath(d)) + ': ' + a + ' vs ' + b:46s} {qr:8.2f} {qm:8.2f} {vr:8.3f} {vm:8.3f}")
    for d1, d2 in itertools.combinations(args.dirs, 2):
        for b in sorted(set(boundaries(d1)) & set(boundaries(d2)), key=["rigid", "ball", "fem"].index):
            (qr, qm, vr, vm), top = difference(shear_curve(os.path.join(d1, b)), shear_curve(os.path.join(d2, b)))
            label = f"{b}: {os.path.basename(os.path.normpath(d1))} vs {os.path.basename(os.path.normpath(d2))}"
            print(f"{label:46s} {qr:8.2f} {qm:8.2f} {vr:8.3f} {vm:8.3f}")


if __name__ == "__main__":
    main()
