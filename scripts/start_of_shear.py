#!/usr/bin/python3
"""How alike do the boundaries of a `flexmem compare --seeds` ensemble start shearing?

    /usr/bin/python3 scripts/start_of_shear.py DIR [--strain 0.002] [--at 0.01,0.02,0.04]

DIR is the --out folder of `flexmem compare CASE --seeds A-B` (DIR/seed-<n>/<boundary>/history.csv)
or of a plain `flexmem compare` (DIR/<boundary>/history.csv).
Per seed and boundary: the change of eps_v (Eq. 28 volume and Voronoi volume, %) from the start of
shearing to --strain of axial strain (linear interpolation between history rows) and of the core
porosity, and on the first shearing row the measured over the applied sigma_3 and the core porosity; then per boundary the mean and standard error
over the seeds, and each membrane's change minus the rigid wall's, paired by seed. With --at, the
mean +- standard error per boundary of q, eps_v (both volumes) and the core porosity at those axial
strains, read from DIR/ensemble.csv, and the paired differences from DIR/ensemble_differences.csv.
Plain-text (Markdown) tables.
"""
import argparse
import csv
import glob
import os
import re
import sys

import numpy as np

ORDER = ["rigid", "ball", "fem"]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def shear_rows(path):
    rows = [r for r in read_csv(path) if r["stage"] in ("shear", "done")]
    if not rows:
        return None  # not sheared yet
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "stage"}


def mean_se(values):
    v = np.asarray(values, dtype=float)
    se = float(np.std(v, ddof=1) / np.sqrt(len(v))) if len(v) > 1 else float("nan")
    return float(np.mean(v)), se


def fmt(m, se, digits, sign="+"):
    return f"{m:{sign}.{digits}f} ± {se:.{digits}f}" if np.isfinite(se) else f"{m:{sign}.{digits}f}"


def start_table(out_dir, strain):
    runs = {}
    folders = sorted(glob.glob(os.path.join(out_dir, "seed-*")), key=lambda p: int(re.sub(r"\D", "", os.path.basename(p))))
    for d in folders or [out_dir]:  # a plain compare folder (no --seeds) is one run per boundary
        seed = int(os.path.basename(d)[5:]) if folders else "run.seed"
        for b in ORDER:
            path = os.path.join(d, b, "history.csv")
            if not os.path.exists(path):
                continue
            c = shear_rows(path)
            if c is None or c["axial_strain"][-1] < strain:
                continue
            dv = 100 * (np.interp(strain, c["axial_strain"], c["volumetric_strain"]) - c["volumetric_strain"][0])
            dvv = 100 * (np.interp(strain, c["axial_strain"], c["volumetric_strain_voronoi"]) - c["volumetric_strain_voronoi"][0])
            dn = np.interp(strain, c["axial_strain"], c["core_porosity_voronoi"]) - c["core_porosity_voronoi"][0]
            s3 = c["sigma3_measured_Pa"][0] / c["sigma3_applied_Pa"][0]
            runs.setdefault(seed, {})[b] = (dv, dvv, 1e4 * dn, s3, c["core_porosity_voronoi"][0])
    if not runs:
        sys.exit(f"start_of_shear: no seed-*/<boundary>/history.csv in {out_dir}")
    names = [b for b in ORDER if any(b in r for r in runs.values())]
    pct = f"{100 * strain:g} %"
    print(f"over the first {pct} of axial strain: eps_v change (Eq. 28 / Voronoi volume, %) and core-porosity change (1e-4); "
          "measured / applied sigma_3 and core porosity at the start of shearing\n")
    print("| seed | " + " | ".join(f"{b}: eps_v Eq. 28 / Voronoi / core porosity / sigma3 ratio / core porosity at start" for b in names) + " |")
    print("| --- |" + " --- |" * len(names))
    for seed, r in runs.items():
        cells = [f"{r[b][0]:+.3f} / {r[b][1]:+.3f} / {r[b][2]:+.1f} / {r[b][3]:.3f} / {r[b][4]:.4f}" if b in r else "—" for b in names]
        print(f"| {seed} | " + " | ".join(cells) + " |")
    cells = []
    for b in names:
        vals = [r[b] for r in runs.values() if b in r]
        cells.append(" / ".join([fmt(*mean_se([v[0] for v in vals]), 3), fmt(*mean_se([v[1] for v in vals]), 3),
                                 fmt(*mean_se([v[2] for v in vals]), 1), fmt(*mean_se([v[3] for v in vals]), 3, ""),
                                 fmt(*mean_se([v[4] for v in vals]), 4, "")]))
    print(f"| mean ± SE | " + " | ".join(cells) + " |")
    if "rigid" in names:
        print(f"\nmembrane minus rigid wall, eps_v change over the first {pct} (paired by seed, %): mean ± SE (largest |difference|)\n")
        print("| boundary | Eq. 28 | Voronoi |")
        print("| --- | --- | --- |")
        for b in names:
            if b == "rigid":
                continue
            pairs = [(r[b][0] - r["rigid"][0], r[b][1] - r["rigid"][1]) for r in runs.values() if b in r and "rigid" in r]
            if not pairs:
                continue
            eq, vo = zip(*pairs)
            print(f"| {b} − rigid | {fmt(*mean_se(eq), 3)} ({max(map(abs, eq)):.3f}) | {fmt(*mean_se(vo), 3)} ({max(map(abs, vo)):.3f}) |")


QUANTITIES = [("q", "_Pa", 1e-3, 1, "q (kPa)"), ("volumetric_strain", "", 100.0, 2, "eps_v Eq. 28 (%)"),
              ("volumetric_strain_voronoi", "", 100.0, 2, "eps_v Voronoi (%)"), ("core_porosity_voronoi", "", 1.0, 4, "core porosity")]


def at_table(out_dir, strains):
    def pick(rows, label_key, label, name, stat, unit, e):
        rs = [r for r in rows if r[label_key] == label]
        x = np.array([float(r["axial_strain"]) for r in rs])
        if len(x) == 0 or e < x[0] - 1e-12 or e > x[-1] + 1e-12:
            return float("nan")
        return float(np.interp(e, x, [float(r[name + stat + unit]) for r in rs]))

    ens = read_csv(os.path.join(out_dir, "ensemble.csv"))
    groups = [g for g in ORDER if any(r["group"] == g for r in ens)]
    print("\nmean ± standard error over the seeds\n")
    print("| axial strain | quantity | " + " | ".join(groups) + " |")
    print("| --- | --- |" + " --- |" * len(groups))
    for e in strains:
        for name, unit, scale, digits, label in QUANTITIES:
            sign = "" if name.startswith("core") else "+"
            cells = [fmt(scale * pick(ens, "group", g, name, "_mean", unit, e), scale * pick(ens, "group", g, name, "_se", unit, e), digits, sign)
                     for g in groups]
            print(f"| {100 * e:g} % | {label} | " + " | ".join(cells) + " |")
    path = os.path.join(out_dir, "ensemble_differences.csv")
    if not os.path.exists(path):
        return
    diffs = read_csv(path)
    pairs = list(dict.fromkeys(r["pair"] for r in diffs))
    if not pairs:
        return
    print("\ndifferences between boundaries, paired by seed: mean ± standard error\n")
    print("| axial strain | quantity | " + " | ".join(pairs) + " |")
    print("| --- | --- |" + " --- |" * len(pairs))
    for e in strains:
        for name, unit, scale, digits, label in QUANTITIES:
            cells = [fmt(scale * pick(diffs, "pair", p, name, "_diff_mean", unit, e), scale * pick(diffs, "pair", p, name, "_diff_se", unit, e), digits)
                     for p in pairs]
            print(f"| {100 * e:g} % | {label} | " + " | ".join(cells) + " |")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dir", help="--out folder of flexmem compare --seeds")
    p.add_argument("--strain", type=float, default=0.002, help="axial strain of the start-of-shear window (default 0.002)")
    p.add_argument("--at", default="", help="comma-separated axial strains for the ensemble table, e.g. 0.01,0.02,0.04")
    args = p.parse_args()
    start_table(args.dir, args.strain)
    if args.at:
        at_table(args.dir, [float(s) for s in args.at.split(",")])


if __name__ == "__main__":
    main()
