// `--set key=value` overrides of a case file: applied as if edited in the file, checked by the
// same type, range and consistency rules, errors naming the override.
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "triaxial/case.hpp"

using namespace flexmem::triaxial;

namespace {

std::string error_of(const std::string& text, const std::vector<std::string>& set) {
  try {
    parse_triaxial_case(text, "case.toml", parse_case_overrides(set));
  } catch (const flexmem::Error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("case overrides: each kind of key takes its TOML value, a bare word for strings", "[triaxial_case][overrides]") {
  const std::string file = "[membrane]\nthickness = 0.3e-3\n[test]\nboundary = \"ball\"\n";
  const TriaxialCase c = parse_triaxial_case(
      file, "case.toml",
      parse_case_overrides({"membrane.thickness=0.6e-3", "test.boundary=fem", "specimen.particle_count = 200",
                            "membrane.auto_density=false", "output.snapshot_strains=[0, 0.08]", "run.name=\"T1 thick\""}));
  CHECK(c.membrane.thickness == 0.6e-3);  // the override wins over the file's line
  CHECK(c.test.boundary == "fem");
  CHECK(c.specimen.particle_count == 200);
  CHECK_FALSE(c.membrane.auto_density);
  CHECK(c.output.snapshot_strains == std::vector<double>{0.0, 0.08});
  CHECK(c.run.name == "T1 thick");
  // The later of two overrides of one key wins, as in a file edited twice.
  CHECK(parse_triaxial_case("", "", parse_case_overrides({"run.seed=3", "run.seed=7"})).run.seed == 7);
  // The resolved case (what the run writes into its outputs) carries the overridden values and reads back the same.
  const std::string resolved = to_toml(c);
  CHECK(contains(resolved, "thickness = 0.0006"));
  CHECK(contains(resolved, "boundary = \"fem\""));
  CHECK(to_toml(parse_triaxial_case(resolved, "echo.toml")) == resolved);
}

TEST_CASE("case overrides: bad keys and values are errors naming the override", "[triaxial_case][overrides]") {
  // Unknown key: names it and lists the section's keys.
  std::string e = error_of("", {"membrane.thicknes=0.6e-3"});
  CHECK(contains(e, "--set membrane.thicknes=0.6e-3"));
  CHECK(contains(e, "unknown key 'membrane.thicknes'"));
  CHECK(contains(e, "thickness"));
  // Unknown section.
  e = error_of("", {"cell.pressure=3"});
  CHECK(contains(e, "unknown key 'cell.pressure'"));
  CHECK(contains(e, "[membrane]"));
  // A value that is not TOML for a number key.
  e = error_of("", {"membrane.thickness=thin"});
  CHECK(contains(e, "--set membrane.thickness=thin"));
  CHECK(contains(e, "'thin' is not a TOML value"));
  CHECK(contains(e, "a number in m"));
  // Out of range: the same message as in a file, with the override in front.
  e = error_of("", {"membrane.thickness=-1e-3"});
  CHECK(contains(e, "--set membrane.thickness=-1e-3: membrane.thickness = -0.001 m is outside (0,"));
  // Wrong type: an integer key given a fraction.
  e = error_of("", {"specimen.particle_count=2.5"});
  CHECK(contains(e, "--set specimen.particle_count=2.5: specimen.particle_count must be an integer"));
  // A word not among the choices.
  e = error_of("", {"test.boundary=shell"});
  CHECK(contains(e, "--set test.boundary=shell"));
  CHECK(contains(e, "\"rigid\""));
  // Consistency checks name the override that broke them: radius_min above the file's radius_max.
  e = error_of("[specimen]\nradius_max = 4e-3\n", {"specimen.radius_min=5e-3"});
  CHECK(contains(e, "--set specimen.radius_min=5e-3: specimen.radius_min = 0.005 m exceeds specimen.radius_max = 0.004 m"));
  // Not key=value at all, or no value.
  e = error_of("", {"membrane.thickness"});
  CHECK(contains(e, "--set membrane.thickness: expected key=value"));
  e = error_of("", {"membrane.thickness="});
  CHECK(contains(e, "no value given for membrane.thickness"));
  // A file key that is wrong is still reported at its file line, not hidden by an unrelated override.
  e = error_of("[membrane]\npoisson = 0.7\n", {"membrane.thickness=0.6e-3"});  // outside (-1, 0.5)
  CHECK(contains(e, "case.toml:2:"));
}

TEST_CASE("case overrides with --quick: the strain keys --quick derives are checked as it sets them", "[triaxial_case][overrides]") {
  // A final strain of 0.002 equals the default history interval (0.002): refused without --quick ...
  CHECK_THROWS_AS(load_triaxial_case("", parse_case_overrides({"test.final_axial_strain=0.002"}), false), flexmem::Error);
  // ... and run with it: --quick writes 15 rows over the final strain, 0.002 / 15, and snapshots at 0 and the end.
  const TriaxialCase q = load_triaxial_case("", parse_case_overrides({"test.final_axial_strain=0.002"}), true);
  CHECK(q.test.final_axial_strain == 0.002);
  CHECK(q.output.strain_interval == Approx(0.002 / 15.0).epsilon(1e-15));
  CHECK(q.output.snapshot_strains == std::vector<double>{0.0, 0.002});
  // A value out of range is still refused with --quick, naming the override.
  try {
    load_triaxial_case("", parse_case_overrides({"test.final_axial_strain=-0.1"}), true);
    FAIL("a negative final strain was accepted");
  } catch (const flexmem::Error& e) {
    CHECK(contains(e.what(), "--set test.final_axial_strain=-0.1"));
  }
}
