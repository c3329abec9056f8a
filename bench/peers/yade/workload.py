# Peer workloads W1 'lattice' and W2 'settle' (bench/PEERS.md) for YADE 2023.02 (Debian package yade):
#   yade -n -x yade/workload.py w1|w2 [STEPS]          (add -jN for N OpenMP threads)
# run from the folder that holds yade/ and data/ (bench/peers/gen_workloads.py writes data/).
#
# How the specification maps onto YADE:
# - FrictMat + Ip2_FrictMat_FrictMat_FrictPhys + Law2_ScGeom_FrictPhys_CundallStrack: linear
#   normal spring, incremental elastic shear spring with a Coulomb cap tan(phi) = 0.26.
# - kn and ks are pinned to 2e6 and 1e6 N/m for every contact (also the polydisperse W2 and the
#   walls) by the MatchMaker 'val' overrides; the material's young = 2e9 Pa, poisson = 0.5 would
#   give the same for two r = 1 mm spheres (kn = E r, ks = poisson kn).
# - YADE's linear law has no contact dashpot: the energy goes out through NewtonIntegrator's
#   non-viscous (Cundall) damping 0.2 (YADE's default), not applied to gravity. This is the one
#   deliberate difference from the LAMMPS/LIGGGHTS decks.
# Prints 'START ...' and 'END ...' summaries (bench/run_bench.sh reads the END line) and a
# 'LOOP ...' line with the wall time of the time loop alone.
import math
import sys
import time

from yade import utils

WORKLOADS = {
    # name: (default steps, wall planes on x, y, z in m, gravity in m/s^2)
    'w1': (5000, (5.0e-6, 27 * 1.99e-3 - 5.0e-6), (0.0, 0.0, 0.0)),
    'w2': (20000, (0.0, 27 * 2.6e-3), (0.0, 0.0, -9.81)),
}


def read_particles(path):
    """Spheres of a LAMMPS data file (atom_style sphere), in id order:
    [(diameter, density, (x, y, z), (vx, vy, vz)), ...]."""
    atoms, velocities, section = {}, {}, None
    with open(path) as f:
        next(f)  # title line
        for line in f:
            words = line.split('#')[0].split()
            if not words:
                continue
            if words[0][0].isalpha():
                section = words[0]
                continue
            if section == 'Atoms':
                atoms[int(words[0])] = [float(v) for v in words[2:7]]
            elif section == 'Velocities':
                velocities[int(words[0])] = tuple(float(v) for v in words[1:4])
    return [(a[0], a[1], tuple(a[2:5]), velocities.get(i, (0.0, 0.0, 0.0))) for i, a in sorted(atoms.items())]


def summary(tag, spheres):
    pairs = walls = 0
    for contact in O.interactions:
        if not contact.isReal:
            continue
        if contact.id1 < spheres and contact.id2 < spheres:
            pairs += 1
        else:
            walls += 1
    bodies = [O.bodies[i] for i in range(spheres)]
    ke_t = sum(0.5 * b.state.mass * b.state.vel.squaredNorm() for b in bodies)
    ke_r = sum(0.5 * sum(b.state.inertia[k] * b.state.angVel[k] ** 2 for k in range(3)) for b in bodies)
    zlow = min(b.state.pos[2] for b in bodies)
    print('%s step %d spheres %d pair_contacts %d wall_contacts %d ke_t %.6e ke_r %.6e zlow %.6e'
          % (tag, O.iter, spheres, pairs, walls, ke_t, ke_r, zlow))


name = sys.argv[1] if len(sys.argv) > 1 else 'w1'
if name not in WORKLOADS:
    sys.exit('workload must be one of: %s' % ', '.join(sorted(WORKLOADS)))
default_steps, (wall_lo, wall_hi), gravity = WORKLOADS[name]
steps = int(sys.argv[2]) if len(sys.argv) > 2 else default_steps

particles = read_particles('data/%s.data' % name)
densities = {rho for _, rho, _, _ in particles}
if len(densities) != 1:
    sys.exit('expected one density in data/%s.data, found %s' % (name, sorted(densities)))
material = O.materials.append(FrictMat(young=2e9, poisson=0.5, frictionAngle=math.atan(0.26),
                                       density=densities.pop(), label='spheres'))
for diameter, _, centre, velocity in particles:
    body = utils.sphere(centre, 0.5 * diameter, material=material)  # mass and inertia from density
    body.state.vel = Vector3(*velocity)
    O.bodies.append(body)
spheres = len(particles)
for axis in range(3):
    for plane in (wall_lo, wall_hi):
        O.bodies.append(utils.wall(plane, axis=axis, material=material))

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
    InteractionLoop(
        [Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
        [Ip2_FrictMat_FrictMat_FrictPhys(kn=MatchMaker(algo='val', val=2.0e6),
                                         ks=MatchMaker(algo='val', val=1.0e6))],
        [Law2_ScGeom_FrictPhys_CundallStrack()]),
    NewtonIntegrator(damping=0.2, gravity=gravity, dampGravity=False),
]
O.dt = 1.0e-6

summary('START', spheres)
start = time.time()
O.run(steps, True)
loop_s = time.time() - start
summary('END', spheres)
print('LOOP %s threads %d steps %d loop_s %.3f' % (name, O.numThreads, steps, loop_s))
