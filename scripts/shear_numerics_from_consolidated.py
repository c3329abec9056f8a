#!/usr/bin/python3
"""Shear the consolidated specimens of one seed ensemble with other integration keys.

    /usr/bin/python3 scripts/shear_numerics_from_consolidated.py SOURCE DEST [--fraction 0.65]
        [--dashpots implicit] [--servo-relaxation 0.78] [--servo-integral-steps 0] [--final-strain 0.16]
        [--snapshots 0,0.04,0.16]

SOURCE is the --out folder of a `flexmem compare --seeds` run; for every SOURCE/seed-<n>/consolidated
the script copies that folder to DEST/seed-<n>/consolidated and rewrites, in the copy's checkpoint.h5,
the stored case (/record/case) to the given keys: run.timestep_fraction, run.dashpots, and when given
consolidation.servo_relaxation (also in the stored cylinder wall's servo, which a continued run keeps),
walls.cylinder_servo_integral_steps (the shear stage sets the cylinder's servo from it),
test.final_axial_strain and output.snapshot_strains (no stage before the shear reads those three).
`flexmem compare` continues only from a specimen consolidated with the same keys; after this it
continues from DEST with those keys set by --set, so every seed is sheared from the same specimen as in
SOURCE: a paired test of the integration keys (docs/time_step.md). The source is never changed.
"""
import argparse
import pathlib
import re
import shutil

import h5py
import numpy as np


def retarget(case, a):
    """The stored case text with the wanted keys set in their sections (added at a section's end when absent)."""
    wanted = {('run', 'timestep_fraction'): repr(a.fraction), ('run', 'dashpots'): f'"{a.dashpots}"'}
    if a.servo_relaxation is not None:
        wanted[('consolidation', 'servo_relaxation')] = repr(a.servo_relaxation)
    if a.servo_integral_steps is not None:
        wanted[('walls', 'cylinder_servo_integral_steps')] = repr(a.servo_integral_steps)
    if a.final_strain is not None:
        wanted[('test', 'final_axial_strain')] = repr(a.final_strain)
    if a.snapshots is not None:
        wanted[('output', 'snapshot_strains')] = '[' + ', '.join(a.snapshots.split(',')) + ']'
    sections = [[None, []]]  # [name, lines], in file order
    for line in case.split('\n'):
        m = re.match(r'^\[(\w+)\]', line)
        if m:
            sections.append([m.group(1), []])
        sections[-1][1].append(line)
    for name, lines in sections:
        for (section, key), value in wanted.items():
            if section != name:
                continue
            hits = [k for k, line in enumerate(lines) if re.match(r'^' + re.escape(key) + r'\s*=', line)]
            if hits:
                lines[hits[0]] = f'{key} = {value}'
            else:
                end = len(lines) - (1 if lines and lines[-1].strip() == '' else 0)
                lines.insert(end, f'{key} = {value}')
    missing = {section for section, _ in wanted} - {name for name, _ in sections}
    if missing:
        raise SystemExit(f'sections not found in the stored case: {sorted(missing)}')
    return '\n'.join(line for _, lines in sections for line in lines)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('source')
    p.add_argument('dest')
    p.add_argument('--fraction', type=float, default=0.65)
    p.add_argument('--dashpots', default='implicit', choices=['implicit', 'half_step'])
    p.add_argument('--servo-relaxation', type=float)
    p.add_argument('--servo-integral-steps', type=float)
    p.add_argument('--final-strain', type=float)
    p.add_argument('--snapshots')
    a = p.parse_args()
    seeds = sorted(pathlib.Path(a.source).glob('seed-*/consolidated/checkpoint.h5'))
    if not seeds:
        raise SystemExit(f'no seed-*/consolidated/checkpoint.h5 under {a.source}')
    for cp in seeds:
        seed = cp.parent.parent.name
        dest = pathlib.Path(a.dest) / seed / 'consolidated'
        if dest.exists():
            raise SystemExit(f'{dest} exists; give a new DEST')
        shutil.copytree(cp.parent, dest)
        with h5py.File(dest / 'checkpoint.h5', 'r+') as f:
            case = f['record/case'][()]
            case = case.decode() if isinstance(case, bytes) else case
            new = retarget(case, a)
            del f['record/case']
            f['record/case'] = np.bytes_(new.encode())
            if a.servo_relaxation is not None:
                v = f['dem/cylinder_walls/values'][()]  # per wall: geometry, then target stress, relaxation, max velocity
                v[:, -2] = a.servo_relaxation
                del f['dem/cylinder_walls/values']
                f['dem/cylinder_walls/values'] = v
        print(f'{dest}: stored case set to the new keys')


if __name__ == '__main__':
    main()
