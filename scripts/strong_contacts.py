#!/usr/bin/python3
"""Strong contacts (paper §7.2, Fig. 10) per boundary over a `flexmem compare --seeds` ensemble.

    /usr/bin/python3 scripts/strong_contacts.py DIR [--boundaries rigid,ball,fem] [--snapshot 1]

Reads every DIR/seed-<n>/<boundary>/triaxial.h5 snapshot `--snapshot` (index; its axial strain is printed)
and, from the specimen-specimen normal contact forces f_n of that snapshot, with <f_n> their mean:
  strong fraction   N(f_n > <f_n>) / N (the paper's strong contacts: normal force above the mean)
  strong load       sum of f_n over the strong contacts / sum of f_n
  P(f_n > 2<f_n>)   and P(f_n > 3<f_n>): the tail of the pdf of f_n / <f_n> that Fig. 10 plots
  <f_n^2>/<f_n>^2   the second moment of the normalised force (1 for equal forces)
Per boundary the mean +- standard error (sample standard deviation / sqrt(n)) over the seeds, then
rigid - membrane paired by seed (same seed: the same consolidated specimen). Markdown tables.
"""
import argparse
import glob
import os
import re

import h5py
import numpy as np

MEASURES = [("strong fraction", 1), ("strong load", 1), ("P(f > 2<f>)", 100), ("P(f > 3<f>)", 100), ("<f^2>/<f>^2", 1)]


def measures(f):
    f = f[f > 0.0]
    m = f.mean()
    strong = f > m
    return [strong.mean(), f[strong].sum() / f.sum(), (f > 2 * m).mean(), (f > 3 * m).mean(), (f * f).mean() / (m * m)]


def mean_se(v):
    v = np.asarray(v, float)
    return v.mean(), (v.std(ddof=1) / np.sqrt(len(v)) if len(v) > 1 else float("nan"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--boundaries", default="rigid,ball,fem")
    ap.add_argument("--snapshot", type=int, default=1)
    a = ap.parse_args()
    boundaries = a.boundaries.split(",")
    seeds = sorted(int(re.sub(r".*seed-", "", d)) for d in glob.glob(os.path.join(a.dir, "seed-*")))
    values, strains = {}, {}
    for s in seeds:
        row = {}
        for b in boundaries:
            path = os.path.join(a.dir, f"seed-{s}", b, "triaxial.h5")
            if not os.path.exists(path):
                break
            with h5py.File(path, "r") as h:
                names = sorted(h["snapshots"].keys())
                if a.snapshot >= len(names):
                    break
                g = h["snapshots"][names[a.snapshot]]
                strains.setdefault(b, []).append(float(g.attrs["axial_strain"]))
                row[b] = measures(g["contacts/normal_force"][()])
        if len(row) == len(boundaries):
            values[s] = row
    if not values:
        raise SystemExit(f"{a.dir}: no seed has snapshot {a.snapshot} for every boundary of {a.boundaries}")
    used = sorted(values)
    eps = np.mean([e for v in strains.values() for e in v])
    print(f"{a.dir}: seeds {','.join(map(str, used))} (n = {len(used)}), snapshot {a.snapshot} at axial strain {100 * eps:.2f} %\n")
    print("| measure | " + " | ".join(boundaries) + " | " + " | ".join(f"rigid - {b}" for b in boundaries if b != "rigid") + " |")
    print("|" + " --- |" * (1 + len(boundaries) + sum(b != "rigid" for b in boundaries)))
    for k, (name, scale) in enumerate(MEASURES):
        unit = " (%)" if scale == 100 else ""
        cells = [f"{scale * m:.3f} ± {scale * e:.3f}" for m, e in (mean_se([values[s][b][k] for s in used]) for b in boundaries)]
        if "rigid" in boundaries:
            for b in boundaries:
                if b == "rigid":
                    continue
                m, e = mean_se([values[s]["rigid"][k] - values[s][b][k] for s in used])
                cells.append(f"{scale * m:+.3f} ± {scale * e:.3f}")
        print(f"| {name}{unit} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
