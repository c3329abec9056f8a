#!/usr/bin/python3
"""Write the particle files of the peer benchmark workloads (specification: bench/PEERS.md).

    /usr/bin/python3 bench/peers/gen_workloads.py [OUTDIR] [--workloads w1,w2]

OUTDIR defaults to bench/peers/data. It receives w1.data ('lattice') and w2.data
('settle'), LAMMPS data files for atom_style sphere (LIGGGHTS: granular) that every
code reads: LAMMPS and LIGGGHTS with read_data, flexmem and the YADE script by
parsing the 'Atoms' and 'Velocities' sections. The files depend only on the seeds
fixed below (numpy's default_rng, PCG64), so every machine writes the same bytes.
Needs numpy.
"""
import argparse
import itertools
import pathlib
import sys

import numpy as np

SIDE = 27                # spheres per lattice edge: 27^3 = 19683 spheres
COUNT = SIDE ** 3
DENSITY = 2500.0         # kg/m^3, every sphere
BOX_MARGIN = 1.0e-3      # m, simulation box beyond the walls on every side

# W1 'lattice'
W1_RADIUS = 1.0e-3       # m
W1_SPACING = 1.99e-3     # m, centre distance of lattice neighbours: overlap 2 r - s = 1e-5 m
W1_WALL_INSET = 5.0e-6   # m, walls at this and 27 s - this: wall overlap also 1e-5 m
W1_SEED = 1
W1_SPEED = 1.0e-3        # m/s, velocity components uniform in [-W1_SPEED, W1_SPEED]

# W2 'settle'
W2_SPACING = 2.6e-3      # m, lattice pitch before the jitter
W2_RADIUS_RANGE = (0.9e-3, 1.1e-3)   # m, radii uniform in this range
W2_JITTER = 1.5e-4       # m, each centre coordinate moved by U(-W2_JITTER, W2_JITTER)
W2_SEED = 2


def lattice_sites(pitch):
    """Centres ((i, j, k) + 1/2) * pitch, listed with i (x) fastest, then j, then k,
    so that sphere id = 1 + i + 27 j + 729 k."""
    k, j, i = np.indices((SIDE, SIDE, SIDE)).reshape(3, -1)
    return (np.column_stack([i, j, k]) + 0.5) * pitch


def neighbour_gaps(centres, radii):
    """Smallest surface gap (negative: overlap) and number of overlapping pairs among
    the 26 lattice neighbours of every site. Enough for both workloads: spheres two
    sites apart are never closer than 2 pitch - 2 jitter."""
    c = centres.reshape(SIDE, SIDE, SIDE, 3)   # axes k, j, i
    r = radii.reshape(SIDE, SIDE, SIDE)
    smallest, touching = np.inf, 0
    for step in itertools.product((-1, 0, 1), repeat=3):
        if step <= (0, 0, 0):                  # each unordered neighbour pair once
            continue
        a = tuple(slice(max(0, -d), SIDE - max(0, d)) for d in step)
        b = tuple(slice(max(0, d), SIDE + min(0, d)) for d in step)
        gap = np.linalg.norm(c[a] - c[b], axis=-1) - r[a] - r[b]
        smallest = min(smallest, float(gap.min()))
        touching += int(np.count_nonzero(gap < 0.0))
    return smallest, touching


def wall_gaps(centres, radii, lo, hi):
    """Per sphere and axis the gap to the two walls at lo and hi (negative: overlap)."""
    return np.concatenate([centres - lo - radii[:, None], hi - centres - radii[:, None]], axis=1)


def build_w1():
    centres = lattice_sites(W1_SPACING)
    radii = np.full(COUNT, W1_RADIUS)
    velocities = np.random.default_rng(W1_SEED).uniform(-W1_SPEED, W1_SPEED, size=(COUNT, 3))
    edge = SIDE * W1_SPACING
    lo, hi = W1_WALL_INSET, edge - W1_WALL_INSET
    gap, pairs = neighbour_gaps(centres, radii)
    walls = wall_gaps(centres, radii, lo, hi)
    wall_contacts = int(np.count_nonzero(walls < 0.0))
    assert pairs == 3 * SIDE ** 2 * (SIDE - 1), pairs
    assert wall_contacts == 6 * SIDE ** 2, wall_contacts
    assert abs(gap + 1e-5) < 1e-12 and abs(walls.min() + 1e-5) < 1e-12, (gap, walls.min())
    note = f"{pairs} pair and {wall_contacts} wall contacts, overlap {-gap:.3e} m"
    title = (f"flexmem peer workload W1 lattice: {COUNT} spheres r = {W1_RADIUS:g} m, spacing {W1_SPACING:g} m, "
             f"walls at {lo:g} and {hi:.6e} m on x y z, seed {W1_SEED}")
    return dict(name="w1", title=title, box=(-BOX_MARGIN, edge + BOX_MARGIN), centres=centres,
                radii=radii, velocities=velocities, note=f"walls at {lo:g} and {hi:.6e} m; {note}")


def build_w2():
    rng = np.random.default_rng(W2_SEED)
    radii = rng.uniform(*W2_RADIUS_RANGE, size=COUNT)                      # first draw: radii
    centres = lattice_sites(W2_SPACING) + rng.uniform(-W2_JITTER, W2_JITTER, size=(COUNT, 3))  # then jitter
    velocities = np.zeros((COUNT, 3))
    edge = SIDE * W2_SPACING
    gap, pairs = neighbour_gaps(centres, radii)
    wall_gap = float(wall_gaps(centres, radii, 0.0, edge).min())
    assert pairs == 0 and gap > 0.0 and wall_gap > 0.0, (pairs, gap, wall_gap)
    title = (f"flexmem peer workload W2 settle: {COUNT} spheres r = U[0.9e-3, 1.1e-3] m, pitch {W2_SPACING:g} m, "
             f"box walls at 0 and {edge:.6e} m on x y z, seed {W2_SEED}")
    return dict(name="w2", title=title, box=(-BOX_MARGIN, edge + BOX_MARGIN), centres=centres,
                radii=radii, velocities=velocities,
                note=f"walls at 0 and {edge:.6e} m; smallest pair gap {gap:.3e} m, smallest wall gap {wall_gap:.3e} m")


def data_file_text(w):
    """LAMMPS data file: title, counts, box, 'Atoms' (id type diameter density x y z) and
    'Velocities' (id vx vy vz wx wy wz), ids from 1 in lattice order."""
    lo, hi = w["box"]
    out = [w["title"], "", f"{COUNT} atoms", "1 atom types", ""]
    out += [f"{lo:.10e} {hi:.10e} {a}lo {a}hi" for a in "xyz"]
    out += ["", "Atoms", ""]
    for n, (d, (x, y, z)) in enumerate(zip(2.0 * w["radii"], w["centres"]), start=1):
        out.append(f"{n} 1 {d:.10e} {DENSITY:.1f} {x:.10e} {y:.10e} {z:.10e}")
    out += ["", "Velocities", ""]
    for n, (vx, vy, vz) in enumerate(w["velocities"], start=1):
        out.append(f"{n} {vx:.10e} {vy:.10e} {vz:.10e} 0 0 0")
    return "\n".join(out) + "\n"


def main(argv):
    here = pathlib.Path(__file__).resolve().parent
    p = argparse.ArgumentParser(description="Write the W1/W2 particle files (bench/PEERS.md).")
    p.add_argument("outdir", nargs="?", default=str(here / "data"), help="output folder (default: %(default)s)")
    p.add_argument("--workloads", default="w1,w2", help="comma-separated subset of w1,w2")
    args = p.parse_args(argv)
    builders = {"w1": build_w1, "w2": build_w2}
    chosen = [s for s in args.workloads.split(",") if s]
    unknown = [s for s in chosen if s not in builders]
    if unknown:
        p.error(f"unknown workload(s) {', '.join(unknown)}; choose from w1, w2")
    outdir = pathlib.Path(args.outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    for name in chosen:
        w = builders[name]()
        path = outdir / f"{name}.data"
        path.write_text(data_file_text(w))
        print(f"{path}: {COUNT} spheres; {w['note']}")


if __name__ == "__main__":
    main(sys.argv[1:])
