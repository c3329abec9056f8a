# flexmem.Case: keys read and set from Python are checked like the case file.
import math

import pytest

import flexmem
from conftest import tiny_case


def test_default_case_holds_the_documented_defaults():
    c = flexmem.Case()
    # cases/README.md: T1 of Table 1 with the ball membrane, sigma_3 = 50 kPa, E = 1.25 MPa (§6.1).
    assert c["test.boundary"] == "ball"
    assert c["test.confining_stress"] == 50e3
    assert c["membrane.young_modulus"] == 1.25e6
    assert c.source == ""
    assert "membrane.thickness" in c and "membrane.thicknes" not in c
    assert set(c.keys()) == {k["key"] for k in flexmem.case_keys()}


def test_a_case_file_is_read(source_dir):
    ball = flexmem.Case(source_dir / "cases" / "T1-ball.toml")
    fem = flexmem.Case(str(source_dir / "cases" / "T1-fem.toml"))
    assert ball["test.boundary"] == "ball" and fem["test.boundary"] == "fem"
    assert fem.source.endswith("T1-fem.toml")


def test_set_and_read_back_every_type():
    c = flexmem.Case()
    c["test.boundary"] = "fem"
    c["specimen.particle_count"] = 300
    c.set("membrane.thickness", 5e-4).set("membrane.auto_density", False)
    c["output.snapshot_strains"] = (0.0, 0.05)
    assert c["test.boundary"] == "fem"
    assert c["specimen.particle_count"] == 300
    assert c["membrane.thickness"] == 5e-4
    assert c["membrane.auto_density"] is False
    assert c["output.snapshot_strains"] == [0.0, 0.05]
    c["test.confining_stress"] = 100000  # an int is a number
    assert c["test.confining_stress"] == 1e5


def test_unknown_key_names_it_and_the_known_keys():
    c = flexmem.Case()
    with pytest.raises(KeyError, match="membrane.thicknes'.*membrane.thickness"):
        c["membrane.thicknes"] = 1e-3
    with pytest.raises(KeyError, match="unknown case key 'nonsense'"):
        c["nonsense"]


@pytest.mark.parametrize("key, value, expected", [
    ("membrane.thickness", "0.3 mm", "a number"),
    ("membrane.thickness", True, "a number"),
    ("specimen.particle_count", 150.5, "an integer"),
    ("membrane.auto_density", 1, "True or False"),
    ("test.boundary", 3, "a string"),
    ("output.snapshot_strains", 0.1, "a list of numbers"),
    ("output.snapshot_strains", [0.0, "x"], "a list of numbers"),
])
def test_wrong_type_names_key_and_value(key, value, expected):
    c = flexmem.Case()
    with pytest.raises(TypeError) as e:
        c[key] = value
    assert key in str(e.value) and expected in str(e.value) and repr(value) in str(e.value)


def test_value_out_of_range_names_key_value_and_range():
    c = flexmem.Case()
    with pytest.raises(ValueError, match=r"membrane.poisson = 0.7 is outside"):
        c["membrane.poisson"] = 0.7
    with pytest.raises(ValueError, match=r"test.confining_stress = -5 Pa is outside \(0, "):
        c["test.confining_stress"] = -5
    with pytest.raises(ValueError, match=r"test.boundary = \"shell\" is not allowed"):
        c["test.boundary"] = "shell"
    with pytest.raises(ValueError, match="nan"):
        c["test.platen_speed"] = math.nan
    assert c["membrane.poisson"] == 0.2 and c["test.boundary"] == "ball"  # unchanged


def test_update_checks_the_keys_together_and_is_all_or_nothing():
    c = flexmem.Case()
    # Each alone would put radius_min above the old radius_max (4 mm); together they are consistent.
    c.update({"specimen.radius_min": 4.5e-3, "specimen.radius_max": 5e-3})
    assert (c["specimen.radius_min"], c["specimen.radius_max"]) == (4.5e-3, 5e-3)
    with pytest.raises(ValueError, match="specimen.radius_min = 0.006 m exceeds specimen.radius_max"):
        c.update({"test.boundary": "rigid", "specimen.radius_min": 6e-3})
    assert c["test.boundary"] == "ball"


def test_a_file_case_error_does_not_point_at_the_file(source_dir):
    c = flexmem.Case(source_dir / "cases" / "T1-ball.toml")
    with pytest.raises(ValueError) as e:
        c["membrane.thickness"] = -1.0
    assert "T1-ball.toml" not in str(e.value) and "membrane.thickness = -1 m" in str(e.value)


def test_bad_case_file_is_a_value_error_naming_the_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[membrane]\nthickness = -2\n")
    with pytest.raises(ValueError, match=r"bad.toml:2: membrane.thickness = -2 m"):
        flexmem.Case(bad)
    with pytest.raises(TypeError, match="case keys are strings"):
        flexmem.Case(set={1: 2})


def test_quick_variant_and_toml_round_trip(tmp_path):
    c = tiny_case("fem")
    # --quick (cases/README.md): sheared to at most 3 %, 15 history rows.
    q = flexmem.Case(quick=True)
    assert q["test.final_axial_strain"] == pytest.approx(0.03)
    assert q["output.strain_interval"] == pytest.approx(0.03 / 15)
    assert flexmem.Case().quick().to_dict() == q.to_dict()
    c.save(tmp_path / "tiny.toml")
    assert flexmem.Case(tmp_path / "tiny.toml").to_dict() == c.to_dict()
    assert flexmem.Case(set={"test.boundary": "rigid"})["test.boundary"] == "rigid"
