# flexmem.compare: several boundaries on one consolidated specimen, read back per boundary.
import numpy as np
import pytest

import flexmem
from conftest import tiny_case


def test_compare_rigid_and_ball_on_one_specimen(tmp_path):
    rows = flexmem.compare(tiny_case("ball"), tmp_path, boundaries=["rigid", "ball"])
    assert [r.boundary for r in rows] == ["rigid", "ball"]
    assert (tmp_path / "compare.csv").read_text().count("\n") == 3  # header + 2 rows
    counts = set()
    for r in rows:
        run = flexmem.read_run(r.run_dir)
        shear = run.shear
        # compare's measures (from the checkpoint) agree with the run folder read independently.
        assert r.measures.peak_q == pytest.approx(shear["q_Pa"].max(), rel=1e-12)
        assert r.measures.final_axial_strain == pytest.approx(shear["axial_strain"][-1], rel=1e-12)
        counts.add(len(run.snapshots[0].particle_radius))
    assert len(counts) == 1  # the same specimen
    # Called again it reads the finished runs back instead of running them, with the wall time
    # each run took (stored in its checkpoint), not the nothing this call spent on it.
    again = flexmem.compare(tiny_case("ball"), tmp_path, boundaries=["rigid", "ball"])
    assert all(r.wall_seconds > 0.0 for r in rows)
    assert [r.wall_seconds for r in again] == [r.wall_seconds for r in rows]
    assert [r.measures.peak_q for r in again] == [r.measures.peak_q for r in rows]


def test_unknown_boundary_is_refused_before_anything_is_written(tmp_path):
    with pytest.raises(ValueError, match="'shell'"):
        flexmem.compare(tiny_case("ball"), tmp_path / "c", boundaries=["rigid", "shell"])
    assert not (tmp_path / "c").exists()
    with pytest.raises(TypeError):
        flexmem.compare(tiny_case("ball"), tmp_path / "c", boundaries="rigid")
