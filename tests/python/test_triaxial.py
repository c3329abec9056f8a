# Triaxial runs from Python and their folders read back as numpy arrays (ball and FEM membranes).
import shutil

import numpy as np
import pytest

import flexmem
from conftest import tiny_case


@pytest.fixture(scope="module")
def ball_run(tmp_path_factory):
    case = tiny_case("ball")
    case["test.confining_stress"] = 40e3
    out = tmp_path_factory.mktemp("ball")
    return case, flexmem.run_triaxial(case, out), flexmem.read_run(out)


def test_ball_run_finishes_and_its_history_is_the_case_sheared(ball_run):
    case, summary, run = ball_run
    assert summary.finished and summary.stage == "done"
    assert run.columns[0] == "stage" and run.table.shape == (len(run.history["step"]), len(run.columns))
    shear = run.shear
    # The cell pressure is the case's sigma_3; q and p by their definitions (q = s1 - s3, p = (s1 + 2 s3) / 3).
    np.testing.assert_array_equal(shear["sigma3_applied_Pa"], 40e3)
    np.testing.assert_allclose(shear["q_Pa"], shear["sigma1_Pa"] - shear["sigma3_applied_Pa"], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(shear["p_Pa"], (shear["sigma1_Pa"] + 2 * shear["sigma3_applied_Pa"]) / 3, rtol=1e-12)
    # Sheared from 0 to the final strain in steps of output.strain_interval (0.002): about 6 rows.
    assert shear["axial_strain"][0] == pytest.approx(0.0, abs=1e-3)
    assert shear["axial_strain"][-1] == pytest.approx(0.01, abs=2e-3)
    assert np.all(np.diff(shear["axial_strain"]) > 0) and 5 <= len(shear["axial_strain"]) <= 8
    # Eq. 30 on the height column: eps_a = ln(H0 / H).
    h = shear["height_m"]
    np.testing.assert_allclose(shear["axial_strain"], np.log(h[0] / h), atol=1e-9)
    assert summary.peak_q == pytest.approx(shear["q_Pa"].max(), rel=1e-12)
    assert set(np.unique(run.history["stage"])) >= {0, 1, 4}
    assert flexmem.stages[4] == "shear"


def test_ball_snapshots_hold_the_specimen_and_the_membrane(ball_run):
    case, summary, run = ball_run
    assert [s.axial_strain for s in run.snapshots] == pytest.approx([0.0, 0.01], abs=2e-3)
    s = run.snapshots[0]
    assert s.particle_position.shape == (summary.particles, 3)
    r = s.particle_radius
    assert r.min() >= case["specimen.radius_min"] - 1e-12 and r.max() <= case["specimen.radius_max"] + 1e-12
    assert s.contact_pairs.shape[1] == 2 and s.contact_pairs.max() < summary.particles
    # Spring minus dashpot: a contact that is opening may pull a little (no clamp in the linear law),
    # but a specimen at sigma_3 is held together by compressive contacts.
    assert np.mean(s.contact_normal_force > 0) > 0.9
    # The membrane balls lie at R = R_wall + gap r (§5.1: 0.012 + 0.925 * 1.5 mm) before it deforms.
    m = s.membrane_position
    assert m.shape == (summary.membrane_balls, 3)
    radius = np.hypot(m[:, 0] - m[:, 0].mean(), m[:, 1] - m[:, 1].mean())
    assert np.median(radius) == pytest.approx(0.012 + 0.925 * 1.5e-3, rel=0.05)
    assert run.membrane_triangles.shape[1] == 3 and run.membrane_triangles.max() < summary.membrane_balls
    with pytest.raises(AttributeError, match="particle_position"):
        s.no_such_array


def test_ball_snapshot_fields_agree_with_positions_and_contacts(ball_run):
    case, summary, run = ball_run
    first, last = run.snapshots[0], run.snapshots[-1]
    # Displacement since the start of shear, and the first snapshot is taken there (axial strain 0).
    np.testing.assert_allclose(last.particle_displacement_shear, last.particle_position - first.particle_position, atol=1e-12)
    np.testing.assert_allclose(last.membrane_displacement_shear, last.membrane_position - first.membrane_position, atol=1e-12)
    # Every specimen-specimen contact counts once at each of its two spheres.
    assert last.particle_contact_count.sum() == 2 * len(last.contact_pairs)
    assert last.membrane_strain_hoop.shape == (len(run.membrane_triangles),)
    assert run.membrane_reference.shape == (summary.membrane_balls, 3)


def test_history_csv_reads_the_same_history(ball_run, tmp_path):
    case, summary, run = ball_run
    only_csv = tmp_path / "csv"
    only_csv.mkdir()
    shutil.copy(run.dir / "history.csv", only_csv / "history.csv")
    from_csv = flexmem.read_run(only_csv)
    assert from_csv.source.endswith("history.csv") and from_csv.columns == run.columns
    # The CSV keeps 10 significant digits.
    np.testing.assert_allclose(from_csv.table, run.table, rtol=1e-9, atol=1e-300)
    assert from_csv.snapshots == []


def test_fem_run_reads_back_its_nodes(tmp_path):
    case = tiny_case("fem")
    summary = flexmem.run_triaxial(case, tmp_path)
    run = flexmem.read_run(tmp_path)
    assert summary.finished and run.shear["axial_strain"][-1] == pytest.approx(0.01, abs=2e-3)
    m = run.snapshots[-1].membrane_position
    assert m.shape == (summary.membrane_balls, 3) and len(run.membrane_triangles) > len(m)  # ~2 triangles per node
    # The FEM membrane's contact surface is at the wall radius: its nodes are within a ball radius of 12 mm.
    radius = np.hypot(m[:, 0] - m[:, 0].mean(), m[:, 1] - m[:, 1].mean())
    assert np.median(radius) == pytest.approx(0.012, abs=1.5e-3)


def test_wrong_argument_types_raise_type_errors(tmp_path):
    with pytest.raises(TypeError):
        flexmem.run_triaxial("cases/T1-ball.toml", tmp_path / "x")  # a path is not a Case
    with pytest.raises(ValueError, match="not a folder"):
        flexmem.read_run(tmp_path / "missing")
    assert not (tmp_path / "x").exists()
