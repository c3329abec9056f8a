#!/bin/bash
# Cost of the FEM membrane against the bonded-ball membrane in the triaxial test, on one
# consolidated specimen and the same hex mesh (flexmem compare --boundaries ball,fem).
# Prints per boundary the wall time of installation + release + shearing, the steps, the time
# step, steps/s, (particles + membrane nodes) x steps / s, the ratio fem / ball, and the load.
# Usage: bench/bench_membranes.sh [CASE.toml] [--quick]   (default: the built-in default case)
# Environment: FLEXMEM=path/to/flexmem (default build-bench/apps/flexmem, built if missing),
#   THREADS=1, WORK_DIR=scratch folder (default: a new temporary one).
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
. "$here/find_flexmem.sh"
THREADS=${THREADS:-1}
WORK=${WORK_DIR:-$(mktemp -d)}
echo "machine load before: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores, threads $THREADS"
OMP_WAIT_POLICY=passive "$FLEXMEM" compare "$@" --boundaries ball,fem --threads "$THREADS" --no-plots -q --out "$WORK" || exit 1
echo "machine load after:  $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "$WORK" <<'PY'
import csv, sys, h5py
work = sys.argv[1]
rows = {r["boundary"]: r for r in csv.DictReader(open(f"{work}/compare.csv"))}
out = {}
for b, r in rows.items():
    with h5py.File(f"{work}/{b}/triaxial.h5", "r") as f:
        last = f["snapshots"][sorted(f["snapshots"].keys())[-1]]
        particles = last["particles/position"].shape[0]
        nodes = last["membrane/position"].shape[0]
    history = list(csv.DictReader(open(f"{work}/{b}/history.csv")))
    first = next(float(h["step"]) for h in history if h["stage"] not in ("generate", "consolidate"))
    wall, steps = float(r["wall_seconds"]), int(r["steps"]) - int(first)
    out[b] = wall
    print(f"{b:5s}: {particles} particles + {nodes} membrane nodes; membrane stages (install, release, shear): "
          f"{steps} steps in {wall:.1f} s = {steps / wall:.0f} steps/s, "
          f"{(particles + nodes) * steps / wall:.3g} (particles + nodes) x steps/s; peak q {float(r['peak_q_Pa']) / 1e3:.2f} kPa")
if "ball" in out and "fem" in out:
    print(f"fem / ball wall time of the membrane stages: {out['fem'] / out['ball']:.2f} (target <= 1.5)")
PY
echo "outputs in $WORK"
