# flexmem.compare_ensemble, flexmem.sweep and flexmem.stiffness: the command line's studies from Python.
import csv

import numpy as np
import pytest

import flexmem
from conftest import SOURCE_DIR, tiny_case


def test_stiffness_gives_table_3():
    # Table 3 of the paper (N/m): E = 1.25 MPa, nu = 0.2, t = 0.3 / 0.6 / 1.0 mm.
    for t, kn, ks in [(0.3e-3, 270.63, 90.21), (0.6e-3, 541.27, 180.42), (1.0e-3, 902.11, 300.70)]:
        k = flexmem.stiffness(1.25e6, 0.2, t)
        assert k["normal_stiffness"] == pytest.approx(kn, rel=2e-5)
        assert k["shear_stiffness"] == pytest.approx(ks, rel=5e-5)
    # Latex: Eq. 25's Ks would be negative; the area model's k_A = (lambda - mu) t with plane-stress
    # lambda = E nu / (1 - nu^2), mu = E / (2 (1 + nu)).
    E, nu, t = 1.25e6, 0.49, 0.3e-3
    k = flexmem.stiffness(E, nu, t)
    assert np.isnan(k["shear_stiffness"])
    assert k["area_stiffness"] == pytest.approx((E * nu / (1 - nu**2) - E / (2 * (1 + nu))) * t, rel=1e-12)
    with pytest.raises(ValueError, match="0.5"):
        flexmem.stiffness(E, 0.5, t)


def shear_column(run_dir, name):
    rows = flexmem.read_run(run_dir).shear
    return rows["axial_strain"], rows[name]


def test_compare_ensemble_mean_and_standard_error_of_two_seeds(tmp_path):
    out = tmp_path / "ens"
    r = flexmem.compare_ensemble(tiny_case("rigid"), out, seeds="1-2", boundaries=["rigid"], jobs=2, threads=1)
    assert sorted(r["ran"]) == [1, 2] and r["reused"] == []
    with open(r["ensemble_csv"]) as f:
        rows = [row for row in csv.DictReader(f) if row["group"] == "rigid"]
    assert rows
    # Each point against the two runs read back and interpolated here: for two samples the mean is
    # (a + b) / 2 and the standard error of the mean s / sqrt(2) = |a - b| / 2.
    a_strain, a_q = shear_column(out / "seed-1" / "rigid", "q_Pa")
    b_strain, b_q = shear_column(out / "seed-2" / "rigid", "q_Pa")
    assert len(rows) >= 4
    for row in rows[1:-1]:
        e = float(row["axial_strain"])
        qa, qb = np.interp(e, a_strain, a_q), np.interp(e, b_strain, b_q)
        assert float(row["q_mean_Pa"]) == pytest.approx(0.5 * (qa + qb), rel=1e-7, abs=1e-6)
        assert float(row["q_se_Pa"]) == pytest.approx(0.5 * abs(qa - qb), rel=1e-7, abs=1e-6)
    # Called again: nothing runs.
    again = flexmem.compare_ensemble(tiny_case("rigid"), out, seeds=[1, 2], boundaries=["rigid"])
    assert sorted(again["reused"]) == [1, 2] and again["ran"] == []


def test_compare_ensemble_refuses_bad_seeds_before_writing(tmp_path):
    with pytest.raises(ValueError, match="3-1"):
        flexmem.compare_ensemble(tiny_case("rigid"), tmp_path / "e", seeds="3-1")
    with pytest.raises(TypeError):
        flexmem.compare_ensemble(tiny_case("rigid"), tmp_path / "e", seeds=[1, "two"])
    assert not (tmp_path / "e").exists()


def test_sweep_writes_one_job_per_value_and_seed(tmp_path):
    out = tmp_path / "sweep"
    runs = flexmem.sweep(SOURCE_DIR / "cases" / "default.toml", out, vary={"membrane.thickness": [0.3e-3, 0.6e-3]},
                         seeds=[1, 2], set={"run.threads": 1}, quick=True)
    assert len(runs) == 4
    assert {r["seed"] for r in runs} == {1, 2}
    assert len({r["group"] for r in runs}) == 2
    assert (out / "Snakefile").is_file()
    snakefile = (out / "Snakefile").read_text()
    assert "membrane.thickness=0.0003" in snakefile and "membrane.thickness=0.0006" in snakefile
    assert "run.threads=1" in snakefile
    with pytest.raises(ValueError, match="membrane.thicknes"):
        flexmem.sweep(None, tmp_path / "bad", vary={"membrane.thicknes": [1e-3]})
    with pytest.raises(ValueError, match="membrane.thickness"):
        flexmem.sweep(None, tmp_path / "bad", vary={"membrane.thickness": [-1.0]})
    assert not (tmp_path / "bad").exists()


def test_report_refuses_bad_arguments_before_writing(tmp_path):
    # The report itself is checked by the command-line test (tests/apps/test_cli_report.cpp); here
    # only that the Python call checks its arguments before it starts anything.
    with pytest.raises(ValueError, match="threads = 0"):
        flexmem.report(tmp_path / "r", quick=True, threads=0)
    with pytest.raises(ValueError, match="jobs = -1"):
        flexmem.report(tmp_path / "r", quick=True, jobs=-1)
    with pytest.raises(ValueError, match="2-1"):
        flexmem.report(tmp_path / "r", quick=True, seeds="2-1")
    assert not (tmp_path / "r").exists()
