#!/usr/bin/python3
"""Triaxial response against the membrane's inertial mass, ball and FEM membrane, paired by seed.

    /usr/bin/python3 scripts/membrane_mass_study.py --arm LABEL BOUNDARY DIR [--arm ...]
        [--pair LABEL_A LABEL_B ...] [--window 0.02,0.06] [--at 0.02,0.04,0.06] [--figure PATH] [--title TEXT]
        [--confinement]

Every DIR is an --out folder of `flexmem compare --seeds ...`; an arm is the BOUNDARY (ball, fem or rigid) runs in it
(DIR/seed-<n>/BOUNDARY). The membrane mass of each run is read from its notes (FEM: "membrane mass"; ball: balls x
4/3 pi r^3 x membrane.density of the stored case x the mass scale). Per arm: the mean +- standard error (sample
standard deviation / sqrt(n)) over the seeds of the mean q over the window (trapezoid on a 0.2 % grid), of q, eps_v
and the barrelling at the --at strains, the release steps and the measured over the applied sigma_3 on the first
shearing row. --pair A B: B - A seed by seed (seeds in both). --figure: the window mean q against the membrane mass
(log axis), +-1 standard error: one curve per --curve NAME "LABEL;LABEL;..." (the arms it joins), or one per boundary.
--confinement: also, per arm and pair, the window means of sigma_1, of the measured sigma_3 (the membrane's contact
force on the particles over 2 pi R H), of q on that sigma_3 and of the stress ratio sigma_1 / measured sigma_3: is a
difference in q one of the confinement the membrane delivers, or of the specimen's strength at a given confinement?
With it the membrane's axial force on each half of the specimen (history columns membrane_axial_force_upper_N /
_lower_N) and q at mid-height: the platen forces corrected by it, (F_top - upper + F_bottom + lower) / 2 over the lab
area, minus the applied sigma_3: the axial load the specimen itself carries at mid-height. And per arm the lowest and
highest measured over applied sigma_3 on any history row in the window (does a servo hold the cell pressure?).
Markdown tables on stdout.
"""
import argparse
import os
import re
import sys
import tomllib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ball_radius_study import mean_se, notes_and_case, run_measures, seed_numbers, text  # noqa: E402


def membrane_mass(run_dir):
    notes, case = notes_and_case(run_dir)
    m = re.search(r"membrane mass ([0-9.e+-]+) kg", notes)
    if m:
        return float(m.group(1))
    m = re.search(r"= (\d+) balls, r = ([0-9.e+-]+) m.*?mass scale ([0-9.e+-]+)", notes)
    if not m or not case:
        return float("nan")
    density = tomllib.loads(case)["membrane"]["density"]
    balls, r, scale = int(m.group(1)), float(m.group(2)), float(m.group(3))
    return balls * 4.0 / 3.0 * np.pi * r**3 * density * scale


def release_steps(run_dir):
    notes, _ = notes_and_case(run_dir)
    m = re.search(r"stage release: (\d+) steps", notes)
    converged = "release converged after" in notes
    return (int(m.group(1)) if m else -1), converged


def read_arm(boundary, folder, strains, window):
    runs = {}
    for seed in seed_numbers(folder):
        r = run_measures(folder, seed, boundary, strains, window)
        if r is None:
            continue
        run_dir = os.path.join(folder, f"seed-{seed}", boundary)
        r["mass"] = membrane_mass(run_dir)
        r["release_steps"], r["converged"] = release_steps(run_dir)
        runs[seed] = r
    return runs


CONFINEMENT = [("mean_sigma1", "sigma_1 (kPa)", 2), ("mean_sigma3_measured", "measured sigma_3 (kPa)", 2),
               ("mean_q_measured", "q on the measured sigma_3 (kPa)", 2), ("mean_stress_ratio", "sigma_1 / measured sigma_3", 3),
               ("mean_axial_upper", "membrane axial force on the upper half (N)", 2),
               ("mean_axial_lower", "on the lower half (N)", 2), ("mean_q_mid_height", "q at mid-height (kPa)", 2)]


def print_confinement(arms, pairs, pct):
    print()
    print(f"| arm (window means over {pct}) | " + " | ".join(name for _, name, _ in CONFINEMENT) + " |")
    print("| --- |" + " --- |" * len(CONFINEMENT))
    for label, (_, runs) in arms.items():
        seeds = sorted(runs)
        print(f"| {label} | " + " | ".join(text([runs[s].get(k, np.nan) for s in seeds], d, False) for k, _, d in CONFINEMENT) + " |")
    for la, lb in pairs:
        ra, rb = arms[la][1], arms[lb][1]
        seeds = sorted(set(ra) & set(rb))
        print(f"| {lb} − {la} (paired, seeds {','.join(map(str, seeds))}) | "
              + " | ".join(text([rb[s].get(k, np.nan) - ra[s].get(k, np.nan) for s in seeds], d) for k, _, d in CONFINEMENT) + " |")
    print()
    print(f"| arm | measured / applied sigma_3 on the history rows in {pct}: lowest–highest over the seeds |")
    print("| --- | --- |")
    for label, (_, runs) in arms.items():
        low = min(r["sigma3_ratio_lowest"] for r in runs.values())
        high = max(r["sigma3_ratio_highest"] for r in runs.values())
        print(f"| {label} | {low:.4f}–{high:.4f} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--arm", nargs=3, action="append", metavar=("LABEL", "BOUNDARY", "DIR"), required=True)
    ap.add_argument("--pair", nargs=2, action="append", default=[], metavar=("A", "B"))
    ap.add_argument("--window", default="0.02,0.06")
    ap.add_argument("--at", default="0.02,0.04,0.06")
    ap.add_argument("--figure")
    ap.add_argument("--curve", nargs=2, action="append", default=[], metavar=("NAME", "LABELS"))
    ap.add_argument("--title", default="")
    ap.add_argument("--confinement", action="store_true")
    a = ap.parse_args()
    window = [float(x) for x in a.window.split(",")]
    strains = [float(x) for x in a.at.split(",")]
    arms = {}
    for label, boundary, folder in a.arm:
        if boundary not in ("ball", "fem", "rigid"):
            sys.exit(f"--arm {label}: boundary '{boundary}' is not ball, fem or rigid")
        if not os.path.isdir(folder):
            sys.exit(f"--arm {label}: no folder {folder}")
        arms[label] = (boundary, read_arm(boundary, folder, strains, window))
        if not arms[label][1]:
            sys.exit(f"--arm {label}: no {boundary} run in {folder} sheared to {max(strains[-1], window[1])}")

    pct = f"{window[0] * 100:g}–{window[1] * 100:g} %"
    at = " / ".join(f"{s * 100:g}" for s in strains)
    print(f"| arm | boundary | seeds | membrane mass (kg): first seed [range] | mean q {pct} (kPa) | q at {at} % (kPa) |"
          f" eps_v at {at} % | barrelling at {at} % | release steps [converged] | sigma_3 measured / applied |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for label, (boundary, runs) in arms.items():
        seeds = sorted(runs)
        mass = [runs[s]["mass"] for s in seeds]
        q = " / ".join(text([runs[s]["q"][k] for s in seeds], 1, False) for k in range(len(strains)))
        ev = " / ".join(text([runs[s]["eps_v"][k] for s in seeds], 2, False) for k in range(len(strains)))
        br = " / ".join(text([runs[s]["barrelling"][k] for s in seeds], 2, False) for k in range(len(strains)))
        steps = [runs[s]["release_steps"] for s in seeds]
        conv = sum(runs[s]["converged"] for s in seeds)
        sig = [runs[s]["sigma3_ratio"] for s in seeds]
        print(f"| {label} | {boundary} | {','.join(map(str, seeds))} | {mass[0]:.4g} [{min(mass):.4g}–{max(mass):.4g}] |"
              f" {text([runs[s]['mean_q'] for s in seeds], 2, False)} | {q} | {ev} | {br} |"
              f" {min(steps)}–{max(steps)} [{conv}/{len(seeds)}] | {min(sig):.3f}–{max(sig):.3f} |")

    if a.pair:
        print()
        print(f"| B − A | seeds | mean q {pct} (kPa) | per seed | q at {at} % (kPa) | eps_v at {at} % | barrelling at {at} % |")
        print("| --- | --- | --- | --- | --- | --- | --- |")
        for la, lb in a.pair:
            if la not in arms or lb not in arms:
                sys.exit(f"--pair {la} {lb}: both must be --arm labels")
            ra, rb = arms[la][1], arms[lb][1]
            seeds = sorted(set(ra) & set(rb))
            if not seeds:
                sys.exit(f"--pair {la} {lb}: no seed in both")
            d = [rb[s]["mean_q"] - ra[s]["mean_q"] for s in seeds]
            per = " / ".join(f"{x:+.2f}".replace("-", "−") for x in d)
            q = " / ".join(text([rb[s]["q"][k] - ra[s]["q"][k] for s in seeds], 1) for k in range(len(strains)))
            ev = " / ".join(text([rb[s]["eps_v"][k] - ra[s]["eps_v"][k] for s in seeds], 2) for k in range(len(strains)))
            br = " / ".join(text([rb[s]["barrelling"][k] - ra[s]["barrelling"][k] for s in seeds], 2) for k in range(len(strains)))
            print(f"| {lb} − {la} | {','.join(map(str, seeds))} | **{text(d, 2)}** | {per} | {q} | {ev} | {br} |")

    if a.confinement:
        print_confinement(arms, a.pair, f"{window[0] * 100:g}–{window[1] * 100:g} %")

    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        curves = [(name, labels.split(";")) for name, labels in a.curve]
        if not curves:
            curves = [(f"{b} membrane", [l for l, (bb, _) in arms.items() if bb == b]) for b in ("ball", "fem")]
        markers = "osD^v<>"
        for k, (name, labels) in enumerate(curves):
            points = []
            for label in labels:
                if label not in arms:
                    sys.exit(f"--curve {name}: '{label}' is not an --arm label")
                runs = arms[label][1]
                seeds = sorted(runs)
                m, _ = mean_se([runs[s]["mass"] for s in seeds])
                q, se = mean_se([runs[s]["mean_q"] for s in seeds])
                points.append((m, q, se if np.isfinite(se) else 0.0))
            if points:
                points.sort()
                x, y, e = (np.array(v) for v in zip(*points))
                ax.errorbar(x, y, yerr=e, marker=markers[k % len(markers)], capsize=3, label=name)
        ax.set_xscale("log")
        ax.set_xlabel("membrane inertial mass (kg)")
        ax.set_ylabel(f"mean q over {pct} (kPa)")
        if a.title:
            ax.set_title(a.title, fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(a.figure, dpi=110)


if __name__ == "__main__":
    main()
