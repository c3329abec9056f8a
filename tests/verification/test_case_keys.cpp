// `--set key=value` for the verification commands: every key settable, read back by name, and
// errors naming the key and the value.
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "verification/case_keys.hpp"
#include "verification/convergence_study.hpp"

using namespace flexmem::verification;

namespace {
std::string error_of(const std::vector<std::string>& set) {
  VerificationCase c;
  try {
    apply_verification_overrides(c, set);
  } catch (const flexmem::Error& e) {
    return e.what();
  }
  return "";
}
bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
}  // namespace

TEST_CASE("verification keys: overrides set the case, the resolved text lists them", "[verification][overrides]") {
  VerificationCase c;
  apply_verification_overrides(c, {"thickness=0.6e-3", "model=fem", "load=pressure", "pressure=250", "ratio=15",
                                   "bond_length=nominal", "end_bond_factor=0.5", "restraint=minimal", "poisson=0.3"});
  CHECK(c.thickness == 0.6e-3);
  CHECK(c.model == MembraneModel::fem);
  CHECK(c.load == VerificationLoad::pressure);
  CHECK(c.pressure == 250.0);
  CHECK(c.cylinder.ratio == 15.0);
  CHECK(c.bond_length == BondLength::nominal);
  CHECK(c.end_bond_factor == 0.5);
  CHECK(c.restraint == Restraint::minimal);
  const std::string text = verification_case_text(c);
  CHECK(contains(text, "thickness = 6e-04"));  // shortest text that reads back the same
  CHECK(contains(text, "model = fem"));
  CHECK(contains(text, "ratio = 15"));
  // Every key appears once in the resolved text.
  for (const VerificationKey& k : verification_keys()) CHECK(contains("\n" + text, "\n" + k.key + " = "));
}

TEST_CASE("verification keys: unknown keys, unparsable and out-of-range values name key and value", "[verification][overrides]") {
  std::string e = error_of({"thicknes=0.6e-3"});
  CHECK(contains(e, "--set thicknes=0.6e-3: unknown key 'thicknes'"));
  CHECK(contains(e, "thickness"));
  e = error_of({"youngs=1.2MPa"});
  CHECK(contains(e, "--set youngs=1.2MPa: '1.2MPa' is not a number"));
  CHECK(contains(e, "Pa"));
  e = error_of({"thickness=0"});
  CHECK(contains(e, "thickness = 0 m is outside (0, 10]"));
  e = error_of({"poisson=0.7"});
  CHECK(contains(e, "poisson = 0.7 is outside (-1, 0.5]"));
  e = error_of({"model=plate"});
  CHECK(contains(e, "model = 'plate' is not allowed; use one of ball, fem, shell"));
  e = error_of({"thickness"});
  CHECK(contains(e, "expected key=value"));
  // The convergence study's own axes are refused with the option that sets them.
  ConvergenceStudy study;
  CHECK_THROWS_WITH(apply_base_overrides(study, {"ratio=20"}), Catch::Contains("--ratios"));
  apply_base_overrides(study, {"thickness=0.6e-3"});
  CHECK(study.base.thickness == 0.6e-3);
}
