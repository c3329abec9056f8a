#!/usr/bin/env python3
"""A quick drained triaxial test driven from Python.

Runs the built-in case (T1, bonded-ball membrane) in its --quick size, sheared to 1 %, reads the
run folder back as numpy arrays, prints the stress-strain rows and plots q and the volumetric
strain against the axial strain.

    PYTHONPATH=build/python /usr/bin/python3 examples/quick_triaxial.py [OUT_DIR]
"""
import pathlib
import sys

import flexmem

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "quick-triaxial")

case = flexmem.Case(quick=True)  # ~150 particles (cases/README.md, --quick)
case.update({
    "test.boundary": "ball",
    "test.final_axial_strain": 0.01,  # a short shear keeps the example within seconds
    "output.strain_interval": 0.001,
    "output.snapshot_strains": [0.0, 0.01],
    "run.threads": 1,
})
summary = flexmem.run_triaxial(case, out)
print(f"{summary.particles} particles, {summary.membrane_balls} membrane balls, {summary.steps} steps")

run = flexmem.read_run(out)
shear = run.shear
print(f"{'eps_a [%]':>10} {'q [kPa]':>10} {'eps_v [%]':>10}")
for eps_a, q, eps_v in zip(shear["axial_strain"], shear["q_Pa"], shear["volumetric_strain"]):
    print(f"{100 * eps_a:10.3f} {q / 1e3:10.3f} {100 * eps_v:10.4f}")
last = run.snapshots[-1]
print(f"last snapshot: {len(last.particle_radius)} particles, {len(last.contact_pairs)} contacts, "
      f"mean normal force {last.contact_normal_force.mean():.3g} N")

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)  # the numbers above are the example's result; the figure is a bonus
fig, (ax_q, ax_v) = plt.subplots(1, 2, figsize=(8, 3.2))
ax_q.plot(100 * shear["axial_strain"], shear["q_Pa"] / 1e3, "o-")
ax_q.set(xlabel="axial strain [%]", ylabel="q [kPa]")
ax_v.plot(100 * shear["axial_strain"], 100 * shear["volumetric_strain"], "o-")
ax_v.set(xlabel="axial strain [%]", ylabel="volumetric strain [%]")
fig.tight_layout()
fig.savefig(out / "quick_triaxial.png", dpi=100)
print(f"figure: {out / 'quick_triaxial.png'}")
