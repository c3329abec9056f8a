# Shared pieces of the Python module tests (run by CTest with PYTHONPATH=build/python).
import os
import pathlib

import pytest

import flexmem

SOURCE_DIR = pathlib.Path(os.environ.get("FLEXMEM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))

# The small case of the C++ run tests (tests/support/tiny_case.hpp): ~260 spheres, sheared to 1 %.
TINY_KEYS = {
    "run.threads": 1,
    "test.final_axial_strain": 0.01,
    "specimen.diameter": 0.024,
    "specimen.height": 0.048,
    "specimen.radius_min": 2.0e-3,
    "specimen.radius_max": 2.4e-3,
    "specimen.porosity": 0.45,
    "consolidation.stress_tolerance": 0.05,
    "consolidation.growth_steps": 3000,
    "consolidation.check_interval": 100,
    "membrane.ball_radius": 1.5e-3,
    "membrane.extension": 0.003,
    "settle.min_steps": 200,
    "settle.max_steps": 6000,
    "output.strain_interval": 0.002,
    "output.snapshot_strains": [0.0, 0.01],
    "output.checkpoint_interval": 0.0,
    "output.progress_interval": 0.0,
}


def tiny_case(boundary):
    case = flexmem.Case()
    case.update(dict(TINY_KEYS, **{"test.boundary": boundary, "run.name": "tiny-" + boundary}))
    return case


@pytest.fixture
def source_dir():
    return SOURCE_DIR
