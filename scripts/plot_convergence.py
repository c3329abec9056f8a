#!/usr/bin/python3
"""Plot a flexmem convergence.csv: |relative error| vs R/r per model and load, against the
mesh's actual dimensions (solid) and the requested ones (dashed), with the paper's 5 % line
and its recommended 35-100 band (Fig. 5 of Qu et al. 2019).

usage: plot_convergence.py CONVERGENCE.csv [OUT.png] [--label-suffix TEXT] [more CSV files ...]
Several CSVs (e.g. --bond-length lattice and nominal runs) are overlaid; the file's folder
name labels its curves. The PNG is written to a temporary name and renamed.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    need = {"ratio", "model", "load", "rel_error", "rel_error_nominal"}
    if not rows or not need.issubset(rows[0].keys()):
        sys.exit(f"plot_convergence: {path} is not a flexmem convergence.csv")
    return rows


def main(argv):
    csvs = [a for a in argv if a.endswith(".csv")]
    pngs = [a for a in argv if a.endswith(".png")]
    if not csvs:
        sys.exit(__doc__)
    out = pngs[0] if pngs else os.path.join(os.path.dirname(csvs[0]) or ".", "convergence.png")
    fig, ax = plt.subplots(figsize=(8, 5.5))
    ax.axvspan(35, 100, color="0.92", label="paper's range R/r = 35-100")
    ax.axhline(5.0, color="red", lw=1.2, ls="-", label="5 % (paper's bound above R/r = 35)")
    ax.axhline(0.2, color="green", lw=1.0, ls=":", label="0.2 % (flexmem target)")
    for path in csvs:
        tag = os.path.basename(os.path.dirname(os.path.abspath(path))) if len(csvs) > 1 else ""
        rows = read(path)
        keys = sorted({(r["model"], r["load"], r.get("poisson", "")) for r in rows})
        several = len({k[2] for k in keys}) > 1
        for model, load, nu in keys:
            sel = sorted((r for r in rows if r["model"] == model and r["load"] == load and r.get("poisson", "") == nu),
                         key=lambda r: float(r["ratio"]))
            x = [float(r["ratio"]) for r in sel]
            name = f"{model} {load}" + (f" nu={float(nu):.3g}" if several else "") + (f" [{tag}]" if tag else "")
            line, = ax.plot(x, [100 * abs(float(r["rel_error"])) for r in sel], "o-", ms=4,
                            label=f"{name}, actual dims")
            ax.plot(x, [100 * abs(float(r["rel_error_nominal"])) for r in sel], "s--", ms=3, color=line.get_color(),
                    alpha=0.6, label=f"{name}, nominal dims")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("radius ratio R / r")
    ax.set_ylabel("|relative error| (%)")
    ax.set_title("Membrane verification: static solve vs analytical (Eq. 26)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    tmp = os.path.join(os.path.dirname(out) or ".", "." + os.path.basename(out) + ".tmp.png")
    fig.savefig(tmp, dpi=130)
    os.replace(tmp, out)


if __name__ == "__main__":
    main(sys.argv[1:])
