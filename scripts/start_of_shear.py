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
With --stages, what the install and release stages did to the specimen (its particles, not its
boundary): the core porosity and coordination at the end of consolidation, of the install stage
and at the start of shearing, the platens' travel in the release stage, the mean radial
displacement of the particles from the consolidated specimen to the start of shearing (core
cylinder and outer layer), and, where the run has a snapshot at the start of shearing and at
--strain (output.snapshot_strains), the eps_v of the particles' outer envelope over that window
beside the Eq. 28 one: pi R_env^2 H, R_env the mean surface radius rho + a of the surface
particles (at the start of shearing the outermost particle of each patch of the lateral surface,
about 1.5 mean particle diameters square; the same particles followed to --strain), so the
membrane draping further into the surface voids does not enter it.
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


def patches(a, R, H):
    """(theta, z) patch counts of the lateral surface, each about 1.5 mean particle diameters square."""
    d = 2.0 * float(np.mean(a))
    return max(4, int(round(2 * np.pi * R / (1.5 * d)))), max(2, int(round(H / (1.5 * d))))


def surface_particles(x, a, nt, nz):
    """Index of the particle with the largest surface radius rho + a in each (theta, z) patch."""
    rho = np.hypot(x[:, 0], x[:, 1])
    it = (((np.arctan2(x[:, 1], x[:, 0]) + np.pi) / (2 * np.pi)) * nt).astype(int) % nt
    z = x[:, 2]
    iz = np.clip(((z - z.min()) / (z.max() - z.min()) * nz).astype(int), 0, nz - 1)
    best = {}
    for i, key in enumerate(zip(it, iz)):
        if key not in best or rho[i] + a[i] > rho[best[key]] + a[best[key]]:
            best[key] = i
    return np.array(sorted(best.values()))


def stage_rows(path):
    rows = read_csv(path)
    last = {}
    for r in rows:
        last.setdefault(r["stage"], []).append(r)
    return last


def stages_table(out_dir, strain):
    import h5py  # only for --stages

    folders = sorted(glob.glob(os.path.join(out_dir, "seed-*")), key=lambda p: int(re.sub(r"\D", "", os.path.basename(p))))
    pct = f"{100 * strain:g} %"
    print(f"\ninstall and release stages, per seed and boundary: core porosity and coordination consolidated → installed → "
          f"start of shear; platen travel in release (% of H); mean radial displacement of the particles from the consolidated "
          f"specimen to the start of shear, core cylinder / outer layer (µm, inward −); eps_v over the first {pct}: Eq. 28 / "
          f"particles' outer envelope (%)\n")
    print("| seed | boundary | core porosity | coordination | release ΔH/H | radial displacement core / outer | eps_v Eq. 28 / envelope |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    env = {}
    for d in folders or [out_dir]:
        seed = int(os.path.basename(d)[5:]) if folders else "run.seed"
        cons_path = os.path.join(d, "consolidated", "checkpoint.h5")
        if not os.path.exists(cons_path):
            continue
        with h5py.File(cons_path, "r") as c:
            x0 = c["dem/particles/position"][()]
            a0 = c["dem/particles/radius_mass_inertia"][:, 0]
        for b in ORDER:
            run = os.path.join(d, b)
            if not os.path.exists(os.path.join(run, "triaxial.h5")) or not os.path.exists(os.path.join(run, "history.csv")):
                continue
            st = stage_rows(os.path.join(run, "history.csv"))
            if "shear" not in st:
                continue
            cons, start = st["consolidate"][-1], st["shear"][0]
            inst = st.get("install", [cons])[-1]
            rel = st.get("release", [])
            dh = 100 * (float(rel[-1]["height_m"]) / float(rel[0]["height_m"]) - 1) if rel else 0.0
            with h5py.File(os.path.join(run, "triaxial.h5"), "r") as f:
                x1 = f["shear_start/particles"][()]
                n = len(x1)
                x, a = x0[:n], a0[:n]
                R = float(np.sqrt(float(cons["area_lab_m2"]) / np.pi))
                rho0, rho1 = np.hypot(x[:, 0], x[:, 1]), np.hypot(x1[:, 0], x1[:, 1])
                dmax = 2 * a.max()
                core, outer = rho0 < R - 2 * dmax, rho0 > R - dmax
                snaps = {round(float(g.attrs["axial_strain"]), 6): g for g in f["snapshots"].values()}
                sh = st["shear"] + st.get("done", [])
                ea = np.array([float(r["axial_strain"]) for r in sh])
                hs = np.array([float(r["height_m"]) for r in sh])
                ev = np.array([float(r["volumetric_strain"]) for r in sh])
                e28 = 100 * (np.interp(strain, ea, ev) - ev[0]) if ea[-1] >= strain else float("nan")
                ee = float("nan")
                s0 = snaps.get(0.0)
                s1 = next((g for e, g in snaps.items() if abs(e - strain) < 1e-4), None)
                if s0 is not None and s1 is not None:
                    H0, H1 = hs[0], float(np.interp(float(s1.attrs["axial_strain"]), ea, hs))
                    p0, p1 = s0["particles/position"][()], s1["particles/position"][()]
                    surf = surface_particles(p0, a, *patches(a, R, H0))  # followed from the start of shearing
                    r0 = float(np.mean(np.hypot(p0[surf, 0], p0[surf, 1]) + a[surf]))
                    r1 = float(np.mean(np.hypot(p1[surf, 0], p1[surf, 1]) + a[surf]))
                    ee = 100 * (1 - r1 ** 2 * H1 / (r0 ** 2 * H0))
                    env.setdefault(seed, {})[b] = (ee, e28)
            cp = " → ".join(f"{float(r['core_porosity_voronoi']):.4f}" for r in (cons, inst, start))
            co = " → ".join(f"{float(r['coordination']):.2f}" for r in (cons, inst, start))
            print(f"| {seed} | {b} | {cp} | {co} | {dh:+.3f} | {1e6 * (rho1 - rho0)[core].mean():+.0f} / {1e6 * (rho1 - rho0)[outer].mean():+.0f} "
                  f"| {e28:+.3f} / {ee:+.3f} |")
    if any("rigid" in r for r in env.values()):
        print(f"\nmembrane minus rigid wall, eps_v over the first {pct} (paired by seed, %): Eq. 28 / particles' outer envelope\n")
        print("| boundary | Eq. 28 | envelope |")
        print("| --- | --- | --- |")
        for b in ORDER[1:]:
            pairs = [(r[b][1] - r["rigid"][1], r[b][0] - r["rigid"][0]) for r in env.values() if b in r and "rigid" in r]
            if pairs:
                eq, en = zip(*pairs)
                print(f"| {b} − rigid | {fmt(*mean_se(eq), 3)} ({max(map(abs, eq)):.3f}) | {fmt(*mean_se(en), 3)} ({max(map(abs, en)):.3f}) |")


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
    p.add_argument("--stages", action="store_true", help="also the install and release stages and the particles' outer envelope (needs h5py)")
    p.add_argument("--at", default="", help="comma-separated axial strains for the ensemble table, e.g. 0.01,0.02,0.04")
    args = p.parse_args()
    start_table(args.dir, args.strain)
    if args.stages:
        stages_table(args.dir, args.strain)
    if args.at:
        at_table(args.dir, [float(s) for s in args.at.split(",")])


if __name__ == "__main__":
    main()
