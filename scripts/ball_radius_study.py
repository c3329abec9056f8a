#!/usr/bin/python3
"""Ball membranes of several R/r against the FEM membrane, on the same consolidated specimens, paired by seed.

    /usr/bin/python3 scripts/ball_radius_study.py --size NAME SOURCE_DIR [BALL_DIR ...] [--size ...]
        [--fem-mesh NAME DIR] [--at 0.02,0.04,0.06] [--window 0.02,0.06] [--csv PATH] [--figure PATH]

Every DIR is an --out folder of `flexmem compare --seeds ...` (DIR/seed-<n>/<boundary>/history.csv). Per specimen
size NAME, SOURCE_DIR holds the ball and the FEM membrane at the source R/r (the reference: its FEM runs, and its
ball runs as the base ball arm); each BALL_DIR holds ball-membrane runs at another membrane.ratio on the same seeds
(`--boundaries ball`). The R/r of each arm is read from its runs' notes (the lattice's actual R/r, whole balls per
ring). --fem-mesh NAME DIR: FEM runs at another mesh on size NAME, compared with the source's FEM runs.
--without-source-ball NAME: for size NAME only the BALL_DIR arms are listed and plotted (a second group on the same
source, e.g. ball arms with another membrane mass).

Each run's shearing rows are read, the mean q over the window (trapezoid of q interpolated on a 0.2 % grid, divided
by the window) and q, eps_v (Eq. 28 and Voronoi volumes) at the --at strains are taken, and per arm the mean +-
standard error (sample standard deviation / sqrt(n)) over the seeds of: the arm's value, ball - FEM (same seed,
the source's FEM run) and ball - base ball (same seed). Only seeds with every run sheared to the last strain enter.
Also per run: whether the release stage converged or stopped at settle.max_steps, its steps, and the measured over
the applied sigma_3 on the first shearing row. Markdown tables on stdout; --csv writes the per-arm means and
standard errors, --figure the difference ball - FEM of the window mean q against R/r (+-1 standard error).
"""
import argparse
import csv
import os
import re
import sys

import h5py
import numpy as np


def shear_columns(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["stage"] in ("shear", "done")]
    if not rows:
        return None
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "stage"}


def notes_and_case(run_dir):
    for name in ("checkpoint.h5", "triaxial.h5"):
        path = os.path.join(run_dir, name)
        if os.path.exists(path):
            with h5py.File(path, "r") as f:
                return f["/record/notes"][()].decode(), f["/record/case"][()].decode()
    return "", ""


def run_measures(folder, seed, boundary, strains, window):
    run_dir = os.path.join(folder, f"seed-{seed}", boundary)
    path = os.path.join(run_dir, "history.csv")
    if not os.path.exists(path):
        return None
    h = shear_columns(path)
    if h is None or h["axial_strain"][-1] < max(strains[-1], window[1]) - 1e-9:
        return None
    e = h["axial_strain"]
    grid = np.linspace(window[0], window[1], int(round((window[1] - window[0]) / 0.002)) + 1)

    def window_mean(column):  # trapezoid mean over the window
        return np.trapz(np.interp(grid, e, column), grid) / (window[1] - window[0])

    out = {
        "mean_q": window_mean(h["q_Pa"]) * 1e-3,
        "mean_sigma1": window_mean(h["sigma1_Pa"]) * 1e-3,
        "mean_sigma3_measured": window_mean(h["sigma3_measured_Pa"]) * 1e-3,
        "mean_q_measured": window_mean(h["q_measured_Pa"]) * 1e-3,
        "mean_stress_ratio": window_mean(h["sigma1_Pa"] / h["sigma3_measured_Pa"]),
    }
    rows = (e >= window[0] - 1e-9) & (e <= window[1] + 1e-9)
    confinement = h["sigma3_measured_Pa"][rows] / h["sigma3_applied_Pa"][rows]  # the history rows inside the window
    out["sigma3_ratio_lowest"], out["sigma3_ratio_highest"] = confinement.min(), confinement.max()
    if "membrane_axial_force_upper_N" in h:  # histories of earlier versions lack these columns
        up, low = h["membrane_axial_force_upper_N"], h["membrane_axial_force_lower_N"]
        if boundary == "rigid" and np.any(np.isnan(up)) and frictionless_cylinder(run_dir):
            # rows of the version that wrote NaN here (also the first part of a run carried on by a later one):
            # a frictionless wall pushes radially only
            up, low = np.nan_to_num(up), np.nan_to_num(low)
        out["mean_axial_upper"] = window_mean(up)
        out["mean_axial_lower"] = window_mean(low)
        # the history column's definition, for rows of the version that wrote only the two forces
        q_mid = 0.5 * (h["top_force_N"] - up + h["bottom_force_N"] + low) / h["area_lab_m2"] - h["sigma3_applied_Pa"]
        if "q_mid_height_Pa" in h:
            q_mid = np.where(np.isnan(h["q_mid_height_Pa"]), q_mid, h["q_mid_height_Pa"])
        out["mean_q_mid_height"] = window_mean(q_mid) * 1e-3
    out |= {
        "q": np.interp(strains, e, h["q_Pa"]) * 1e-3,
        "eps_v": np.interp(strains, e, h["volumetric_strain"]) * 100.0,
        "eps_v_voronoi": np.interp(strains, e, h["volumetric_strain_voronoi"]) * 100.0,
        "barrelling": np.interp(strains, e, h["barrelling"]) * 100.0,
        "sigma3_ratio": h["sigma3_measured_Pa"][0] / h["sigma3_applied_Pa"][0],
    }
    text, case = notes_and_case(run_dir)
    m = re.search(r"R/r = ([0-9.]+)\)", text)  # the ball lattice's actual R/r; the FEM mesh: membrane.ratio
    if not m:
        m = re.search(r"^ratio = ([0-9.e+-]+)", case, re.M)
    out["ratio"] = float(m.group(1)) if m else float("nan")
    m = re.search(r"membrane: .*?= (\d+) balls", text)
    out["balls"] = int(m.group(1)) if m else 0
    m = re.search(r"= (\d+) nodes", text)
    out["nodes"] = int(m.group(1)) if m else 0
    m = re.search(r"release converged after (\d+) steps", text)
    if m:
        out["release"] = f"converged, {m.group(1)} steps"
    else:
        m = re.search(r"stage release stopped at settle.max_steps = (\d+).*?measured sigma_3 error ([0-9.e+-]+)", text)
        out["release"] = f"**max_steps {m.group(1)}** (sigma_3 error {m.group(2)})" if m else "?"
    return out


def frictionless_cylinder(run_dir):
    _, case = notes_and_case(run_dir)
    m = re.search(r"^cylinder_friction = ([0-9.e+-]+)", case, re.M)
    return m is None or float(m.group(1)) == 0.0  # the key's default is 0


def seed_numbers(folder):
    return sorted(int(n[5:]) for n in os.listdir(folder) if n.startswith("seed-") and n[5:].isdigit())


def mean_se(values):
    v = np.asarray(values, dtype=float)
    return float(v.mean()), (float(v.std(ddof=1) / np.sqrt(len(v))) if len(v) > 1 else float("nan"))


def text(values, digits, sign=True):
    m, se = mean_se(values)
    head = f"{m:+.{digits}f}" if sign else f"{m:.{digits}f}"
    out = f"{head} ± {se:.{digits}f}" if np.isfinite(se) else head
    return out.replace("-", "−")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--size", nargs="+", action="append", required=True, metavar="NAME DIR",
                   help="size name, the source ensemble (ball and FEM), then ball-only ensembles")
    p.add_argument("--fem-mesh", nargs=2, action="append", default=[], metavar=("NAME", "DIR"))
    p.add_argument("--without-source-ball", action="append", default=[], metavar="NAME",
                   help="size NAME: list and plot only its BALL_DIR arms (the source's ball runs stay the base)")
    p.add_argument("--at", default="0.02,0.04,0.06")
    p.add_argument("--window", default="0.02,0.06")
    p.add_argument("--csv")
    p.add_argument("--figure")
    args = p.parse_args()
    strains = [float(s) for s in args.at.split(",")]
    window = [float(s) for s in args.window.split(",")]
    wl = f"{100 * window[0]:g}–{100 * window[1]:g} %"
    csv_rows = []
    for group in args.size:
        if len(group) < 2:
            sys.exit("--size: give a name and at least the source folder")
        name, source, balls = group[0], group[1], group[2:]
        arms = [source] + balls
        seeds = [s for s in seed_numbers(source)
                 if all(run_measures(d, s, "ball", strains, window) for d in arms)
                 and run_measures(source, s, "fem", strains, window)]
        if not seeds:
            print(f"## {name}: no seed has every run sheared to {strains[-1]}\n")
            continue
        fem = {s: run_measures(source, s, "fem", strains, window) for s in seeds}
        runs = {(d, s): run_measures(d, s, "ball", strains, window) for d in arms for s in seeds}
        arms.sort(key=lambda d: runs[d, seeds[0]]["ratio"])
        if name in args.without_source_ball:
            arms.remove(source)  # still the base of "ball − base ball"
        print(f"## {name}: seeds {', '.join(map(str, seeds))} (n = {len(seeds)}); FEM and base ball from {source}\n")
        fem_mean = np.array([fem[s]["mean_q"] for s in seeds])
        print(f"FEM membrane (R/r {fem[seeds[0]]['ratio']:.2f} mesh, {fem[seeds[0]]['nodes']} nodes for seed "
              f"{seeds[0]}): mean q over {wl} {text(fem_mean, 2, False)} kPa\n")
        print(f"| R/r (balls) | folder | ball mean q {wl} (kPa) | ball − FEM | per seed | ball − base ball | per seed | "
              "ball − the next coarser ball | (ball − FEM) / (base ball − FEM) |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        previous = None
        base_gap = np.array([runs[source, s]["mean_q"] - fem[s]["mean_q"] for s in seeds])
        for d in arms:
            r0 = runs[d, seeds[0]]
            v = np.array([runs[d, s]["mean_q"] for s in seeds])
            gap = v - fem_mean
            dbase = v - np.array([runs[source, s]["mean_q"] for s in seeds])
            ratio = gap.mean() / base_gap.mean()
            each = lambda x: " / ".join(f"{y:+.2f}" for y in x).replace("-", "−")
            step = text(v - previous, 2) if previous is not None else ""
            previous = v
            print(f"| {r0['ratio']:.2f} ({r0['balls']}) | {os.path.basename(d.rstrip('/'))} | {text(v, 2, False)} | "
                  f"**{text(gap, 2)}** | {each(gap)} | {text(dbase, 2)} | {each(dbase)} | {step} | {ratio:.2f} |")
            gm, gse = mean_se(gap)
            bm, bse = mean_se(dbase)
            csv_rows.append({"size": name, "folder": d, "ratio": r0["ratio"], "balls": r0["balls"], "n": len(seeds),
                             "fem_ratio": fem[seeds[0]]["ratio"],
                             "mean_q": v.mean(), "ball_minus_fem": gm, "ball_minus_fem_se": gse,
                             "ball_minus_base": bm, "ball_minus_base_se": bse})
        print()
        for key, unit, digits in (("q", "q (kPa)", 1), ("eps_v", "eps_v, Eq. 28 (%)", 2),
                                  ("eps_v_voronoi", "eps_v, Voronoi (%)", 2), ("barrelling", "barrelling (%)", 2)):
            print(f"### {name}, {unit}: ball / ball − FEM / ball − base ball (paired)\n")
            print("| R/r | " + " | ".join(f"{100 * e:g} %" for e in strains) + " |")
            print("| --- |" + " --- |" * len(strains))
            f = np.array([fem[s][key] for s in seeds])
            b0 = np.array([runs[source, s][key] for s in seeds])
            print("| FEM | " + " | ".join(text(f[:, i], digits, False) for i in range(len(strains))) + " |")
            for d in arms:
                v = np.array([runs[d, s][key] for s in seeds])
                cells = [f"{text(v[:, i], digits, False)} / **{text(v[:, i] - f[:, i], digits)}** / "
                         f"{text(v[:, i] - b0[:, i], digits)}" for i in range(len(strains))]
                print(f"| {runs[d, seeds[0]]['ratio']:.2f} | " + " | ".join(cells) + " |")
            print()
        print(f"### {name}: release stage and measured / applied sigma_3 on the first shearing row\n")
        print("| R/r | " + " | ".join(f"seed {s}" for s in seeds) + " |")
        print("| --- |" + " --- |" * len(seeds))
        for d in arms:
            print(f"| ball {runs[d, seeds[0]]['ratio']:.2f} | " + " | ".join(
                f"{runs[d, s]['release']}; {runs[d, s]['sigma3_ratio']:.3f}" for s in seeds) + " |")
        print(f"| FEM {fem[seeds[0]]['ratio']:.2f} | " + " | ".join(
            f"{fem[s]['release']}; {fem[s]['sigma3_ratio']:.3f}" for s in seeds) + " |")
        print()
    for name, d in args.fem_mesh:
        source = next((g[1] for g in args.size if g[0] == name), None)
        if source is None:
            sys.exit(f"--fem-mesh {name}: no --size {name}")
        seeds = [s for s in seed_numbers(d) if run_measures(d, s, "fem", strains, window)
                 and run_measures(source, s, "fem", strains, window)]
        if not seeds:
            print(f"## {name}: FEM mesh check {d}: no seed finished\n")
            continue
        a = {s: run_measures(source, s, "fem", strains, window) for s in seeds}
        b = {s: run_measures(d, s, "fem", strains, window) for s in seeds}
        print(f"## {name}: FEM mesh R/r {b[seeds[0]]['ratio']:.2f} ({b[seeds[0]]['nodes']} nodes) − R/r "
              f"{a[seeds[0]]['ratio']:.2f} ({a[seeds[0]]['nodes']} nodes), seeds {', '.join(map(str, seeds))}\n")
        dm = np.array([b[s]["mean_q"] - a[s]["mean_q"] for s in seeds])
        print(f"mean q over {wl}: {text([b[s]['mean_q'] for s in seeds], 2, False)} against "
              f"{text([a[s]['mean_q'] for s in seeds], 2, False)} kPa, paired **{text(dm, 2)}** kPa "
              f"(per seed {' / '.join(f'{x:+.2f}' for x in dm).replace('-', '−')})\n")
        for key, unit, digits in (("q", "q (kPa)", 1), ("eps_v", "eps_v, Eq. 28 (%)", 2)):
            dd = np.array([b[s][key] - a[s][key] for s in seeds])
            print(f"{unit} fine − coarse at " + ", ".join(
                f"{100 * e:g} %: {text(dd[:, i], digits)}" for i, e in enumerate(strains)) + "\n")
        print("release / sigma_3 at start: " + "; ".join(f"seed {s}: {b[s]['release']}, {b[s]['sigma3_ratio']:.3f}"
                                                       for s in seeds) + "\n")
        group = next(g for g in args.size if g[0] == name)
        print(f"| ball arm, seeds {', '.join(map(str, seeds))} | ball − FEM (source mesh) | ball − FEM (this mesh) |")
        print("| --- | --- | --- |")
        for ball_dir in group[1:]:
            r = {s: run_measures(ball_dir, s, "ball", strains, window) for s in seeds}
            if not all(r.values()):
                continue
            print(f"| R/r {r[seeds[0]]['ratio']:.2f} | {text([r[s]['mean_q'] - a[s]['mean_q'] for s in seeds], 2)} | "
                  f"{text([r[s]['mean_q'] - b[s]['mean_q'] for s in seeds], 2)} |")
        print()
        m0 = mean_se(dm)
        csv_rows.append({"size": name, "folder": d, "ratio": b[seeds[0]]["ratio"], "balls": 0, "n": len(seeds),
                         "fem_ratio": a[seeds[0]]["ratio"],
                         "mean_q": np.mean([b[s]["mean_q"] for s in seeds]), "ball_minus_fem": float("nan"),
                         "ball_minus_fem_se": float("nan"), "ball_minus_base": m0[0], "ball_minus_base_se": m0[1]})
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(csv_rows[0]))
            w.writeheader()
            w.writerows(csv_rows)
    if args.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        for (name, marker) in zip(dict.fromkeys(r["size"] for r in csv_rows), "osd^v"):
            rows = [r for r in csv_rows if r["size"] == name and np.isfinite(r["ball_minus_fem"])]
            ax.errorbar([r["ratio"] for r in rows], [r["ball_minus_fem"] for r in rows],
                        yerr=[r["ball_minus_fem_se"] for r in rows], marker=marker, capsize=4,
                        label=f"{name}, FEM mesh R/r {rows[0]['fem_ratio']:g} (n = {rows[0]['n']} seeds)")
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_xlabel("membrane R/r (ball membrane; FEM reference at the source mesh)")
        ax.set_ylabel(f"ball − FEM, mean q over {wl} (kPa)")
        ax.set_title("Ball − FEM membrane, paired by seed (± 1 SE)")
        ax.legend(loc="upper center", fontsize=8)
        fig.tight_layout()
        fig.savefig(args.figure, dpi=110)


if __name__ == "__main__":
    main()
