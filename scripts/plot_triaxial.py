#!/usr/bin/python3
"""Figures of a flexmem triaxial run (or an overlay of several runs).

Single run (writes PNGs into the run directory unless --out is given):
    /usr/bin/python3 scripts/plot_triaxial.py RUN_DIR
      q_and_volumetric_strain.png  q and eps_v vs eps_a          (paper Figs. 6b, 7)
      anisotropy.png               anisotropy degree a vs eps_a  (Fig. 13, Eq. 42)
      fabric.png                   principal fabric values       (Fig. 12, Eq. 32)
      force_pdf.png                PDF of f_n / <f_n>            (Fig. 10)
      membrane_profile.png         membrane radius vs height     (barrelling, Fig. 8)

Overlay of several runs (paper-style comparisons, one curve per run, labelled by run name):
    /usr/bin/python3 scripts/plot_triaxial.py --overlay RUN_A RUN_B ... --out DIR
      overlay_q.png (Figs. 6b / 14), overlay_volumetric_strain.png (Fig. 7),
      overlay_anisotropy.png (Fig. 13), overlay_force_pdf.png (Fig. 10, last snapshot),
      overlay_membrane_profile.png (barrelling, Fig. 8, last snapshot of each membrane run)

Inputs: RUN_DIR/history.csv (columns named with units, written as the run goes) and, for
the PDFs and profiles, RUN_DIR/triaxial.h5 (/snapshots/NNNN/{pdf,profile}). Needs Debian's
python3 with numpy, h5py and matplotlib.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import h5py
except ImportError:  # the history figures still work without h5py
    h5py = None


def read_history(run_dir):
    path = os.path.join(run_dir, "history.csv")
    if not os.path.exists(path):
        sys.exit(f"plot_triaxial: {path} not found (is {run_dir} a flexmem triaxial output folder?)")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_triaxial: {path} has no rows yet")
    cols = {}
    for key in rows[0]:
        values = [r[key] for r in rows]
        try:
            cols[key] = np.array([float(v) for v in values])
        except ValueError:
            cols[key] = np.array(values)
    return cols


def shear_rows(h):
    mask = h["stage"] == "shear"
    return {k: v[mask] for k, v in h.items()}


def run_name(run_dir):
    if h5py is not None:
        path = os.path.join(run_dir, "triaxial.h5")
        if os.path.exists(path):
            with h5py.File(path, "r") as f:
                name = f["/"].attrs.get("name")
                if name is not None:
                    return name.decode() if isinstance(name, bytes) else str(name)
    return os.path.basename(os.path.normpath(run_dir))


def snapshots(run_dir):
    """[(axial_strain, group dict)] of the snapshots in triaxial.h5 (empty without h5py)."""
    path = os.path.join(run_dir, "triaxial.h5")
    if h5py is None or not os.path.exists(path):
        return []
    out = []
    with h5py.File(path, "r") as f:
        if "snapshots" not in f:
            return []
        for key in sorted(f["snapshots"].keys()):
            g = f["snapshots"][key]
            item = {"strain": float(g.attrs.get("axial_strain", np.nan))}
            for name in ("pdf/bin_edges", "pdf/density", "profile/z", "profile/radius"):
                if name in g and g[name].size > 0:  # the rigid boundary has no membrane profile
                    item[name] = np.array(g[name])
            out.append(item)
    return out


def percent(x):
    return 100.0 * np.asarray(x)


def plot_single(run_dir, out_dir):
    h = read_history(run_dir)
    s = shear_rows(h)
    name = run_name(run_dir)
    written = []

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
    a1.plot(percent(s["axial_strain"]), s["q_Pa"] / 1e3, "k-")
    a1.set_ylabel("deviator stress q (kPa)")
    a1.set_title(name)
    a2.plot(percent(s["axial_strain"]), percent(s["volumetric_strain"]), "k-", label="Eq. 28 (divergence)")
    if "volumetric_strain_radial" in s:
        a2.plot(percent(s["axial_strain"]), percent(s["volumetric_strain_radial"]), "r--", label="Eq. 29 (radial polyhedron)")
    a2.set_xlabel("axial strain (%)")
    a2.set_ylabel("volumetric strain (%, compression +)")
    a2.legend()
    for a in (a1, a2):
        a.grid(alpha=0.3)
    written.append(save(fig, out_dir, "q_and_volumetric_strain.png"))

    fig, a = plt.subplots(figsize=(6, 4))
    a.plot(percent(s["axial_strain"]), s["anisotropy_a"], "k-")
    a.set_xlabel("axial strain (%)")
    a.set_ylabel("anisotropy degree a (Eq. 42)")
    a.set_title(name)
    a.grid(alpha=0.3)
    written.append(save(fig, out_dir, "anisotropy.png"))

    fig, a = plt.subplots(figsize=(6, 4))
    for k, style in ((1, "k-"), (2, "b--"), (3, "r-.")):
        a.plot(percent(s["axial_strain"]), s[f"fabric_{k}"], style, label=f"phi_{k}{k}")
    a.set_xlabel("axial strain (%)")
    a.set_ylabel("principal fabric (Eq. 32)")
    a.set_title(name)
    a.legend()
    a.grid(alpha=0.3)
    written.append(save(fig, out_dir, "fabric.png"))

    snaps = snapshots(run_dir)
    with_pdf = [x for x in snaps if "pdf/density" in x]
    if with_pdf:
        fig, a = plt.subplots(figsize=(6, 4))
        for x in with_pdf:
            e = x["pdf/bin_edges"]
            d = x["pdf/density"]
            c = 0.5 * (e[1:] + e[:-1])
            keep = d > 0
            a.semilogy(c[keep], d[keep], "o-", ms=3, label=f"eps_a = {100 * x['strain']:.1f} %")
        a.set_xlabel("f_n / <f_n>")
        a.set_ylabel("probability density")
        a.set_title(name)
        a.legend()
        a.grid(alpha=0.3, which="both")
        written.append(save(fig, out_dir, "force_pdf.png"))
    with_profile = [x for x in snaps if "profile/radius" in x]
    if with_profile:
        fig, a = plt.subplots(figsize=(4.5, 6))
        for x in with_profile:
            a.plot(1e3 * x["profile/radius"], 1e3 * x["profile/z"], "o-", ms=3, label=f"eps_a = {100 * x['strain']:.1f} %")
        a.set_xlabel("membrane radius (mm)")
        a.set_ylabel("height (mm)")
        a.set_title(name)
        a.legend()
        a.grid(alpha=0.3)
        written.append(save(fig, out_dir, "membrane_profile.png"))
    return written


def plot_overlay(run_dirs, out_dir):
    runs = [(run_name(d), shear_rows(read_history(d)), d) for d in run_dirs]
    written = []
    for column, ylabel, scale, filename in (
        ("q_Pa", "deviator stress q (kPa)", 1e-3, "overlay_q.png"),
        ("volumetric_strain", "volumetric strain (%, compression +)", 100.0, "overlay_volumetric_strain.png"),
        ("anisotropy_a", "anisotropy degree a (Eq. 42)", 1.0, "overlay_anisotropy.png"),
    ):
        fig, a = plt.subplots(figsize=(6, 4))
        for name, s, _ in runs:
            a.plot(percent(s["axial_strain"]), scale * s[column], label=name)
        a.set_xlabel("axial strain (%)")
        a.set_ylabel(ylabel)
        a.legend()
        a.grid(alpha=0.3)
        written.append(save(fig, out_dir, filename))
    fig, a = plt.subplots(figsize=(6, 4))
    any_pdf = False
    for name, _, d in runs:
        with_pdf = [x for x in snapshots(d) if "pdf/density" in x]
        if not with_pdf:
            continue
        x = with_pdf[-1]
        e, dens = x["pdf/bin_edges"], x["pdf/density"]
        c = 0.5 * (e[1:] + e[:-1])
        keep = dens > 0
        a.semilogy(c[keep], dens[keep], "o-", ms=3, label=f"{name} (eps_a = {100 * x['strain']:.1f} %)")
        any_pdf = True
    if any_pdf:
        a.set_xlabel("f_n / <f_n>")
        a.set_ylabel("probability density")
        a.legend()
        a.grid(alpha=0.3, which="both")
        written.append(save(fig, out_dir, "overlay_force_pdf.png"))
    else:
        plt.close(fig)
    fig, a = plt.subplots(figsize=(4.5, 6))
    any_profile = False
    for name, _, d in runs:
        with_profile = [x for x in snapshots(d) if "profile/radius" in x]
        if not with_profile:  # the rigid wall has no membrane
            continue
        x = with_profile[-1]
        a.plot(1e3 * x["profile/radius"], 1e3 * x["profile/z"], "o-", ms=3, label=f"{name} (eps_a = {100 * x['strain']:.1f} %)")
        any_profile = True
    if any_profile:
        a.set_xlabel("membrane radius (mm)")
        a.set_ylabel("height (mm)")
        a.legend()
        a.grid(alpha=0.3)
        written.append(save(fig, out_dir, "overlay_membrane_profile.png"))
    else:
        plt.close(fig)
    return written


def save(fig, out_dir, filename):
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, filename)
    tmp = os.path.join(out_dir, "." + filename + ".tmp.png")
    fig.tight_layout()
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    os.replace(tmp, path)  # a figure appears whole or not at all
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", help="run output folder(s)")
    parser.add_argument("--overlay", action="store_true", help="one figure per quantity with every run overlaid")
    parser.add_argument("--out", help="folder for the PNGs (default: the run folder; required with --overlay)")
    args = parser.parse_args()
    if args.overlay:
        if not args.out:
            parser.error("--overlay needs --out DIR")
        written = plot_overlay(args.runs, args.out)
    else:
        if len(args.runs) != 1 and args.out:
            parser.error("--out with several runs needs --overlay")
        written = []
        for d in args.runs:
            written += plot_single(d, args.out or d)
    for w in written:
        print(w)


if __name__ == "__main__":
    main()
