# verify and convergence from Python against the thin-cylinder closed forms.
import math

import pytest

import flexmem

E, T = 1.25e6, 3e-4  # the verify defaults (paper §4.6)
# Both models are within 0.2 % of the closed forms from R/r = 10 on (docs/verification.md).
TOLERANCE = 3e-3


def test_fem_tension_matches_the_closed_form(tmp_path):
    F = 0.1
    r = flexmem.verify(load="tension", model="fem", ratio=10, force=F, out=tmp_path)
    # Axial force F on a tube of wall area 2 pi R t: elongation F H / (2 pi R t E), with the mesh's actual R and H.
    closed = F * r["height"] / (2 * math.pi * r["perimeter_radius"] * T * E)
    assert r["numeric"] == pytest.approx(closed, rel=TOLERANCE)
    assert r["displacements"].shape == r["mesh_nodes"].shape
    assert {"summary.json", "profile.csv", "result.h5", "result.xdmf"} <= {p.name for p in tmp_path.iterdir()}


def test_fem_free_pressure_matches_the_hoop_strain():
    p = 100.0
    r = flexmem.verify(load="pressure", model="fem", ratio=10, pressure=p)
    # Free ends: hoop stress p R / t alone, u_r = p R^2 / (E t) at mid-height.
    closed = p * r["perimeter_radius"] ** 2 / (E * T)
    assert r["numeric"] == pytest.approx(closed, rel=TOLERANCE)


def test_convergence_rows_and_csv(tmp_path):
    rows = flexmem.convergence(tmp_path, ratios=[10, 15], models=["fem", "ball"])
    assert sorted((row["ratio"], row["model"]) for row in rows) == [(10, "ball"), (10, "fem"), (15, "ball"), (15, "fem")]
    assert (tmp_path / "convergence.csv").read_text().count("\n") == 5
    for row in rows:
        closed = 0.1 * row["height"] / (2 * math.pi * row["perimeter_radius"] * T * E)
        assert row["numeric"] == pytest.approx(closed, rel=TOLERANCE)


def test_bad_options_name_the_option_and_value(tmp_path):
    with pytest.raises(ValueError, match="model = 'beam'"):
        flexmem.verify(model="beam")
    with pytest.raises(TypeError, match="ratio must be a number, got str 'ten'"):
        flexmem.verify(ratio="ten")
    with pytest.raises(TypeError, match="unknown option 'ratios'"):
        flexmem.verify(ratios=[10])
    with pytest.raises(ValueError, match="poisson"):
        flexmem.verify(poisson=0.7, out=tmp_path / "v")
    assert not (tmp_path / "v").exists()
    with pytest.raises(TypeError, match="models="):
        flexmem.convergence(tmp_path / "c", model="ball")
