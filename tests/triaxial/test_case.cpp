// The triaxial case file: defaults, round trip, errors that name key, value, range and
// file:line, the paper cases against Tables 1-3, and the README covering every key.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "triaxial/case.hpp"
#include "dem/membrane_stiffness.hpp"
#include "core/error.hpp"
#include "tests/support/files.hpp"

using namespace flexmem::triaxial;

using flexmem::testing::fresh_dir;
using flexmem::testing::slurp;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_triaxial_case(text, "case.toml");
  } catch (const flexmem::Error& e) {
    return e.what();
  }
  return "";
}


}  // namespace

TEST_CASE("triaxial case: defaults are valid and round-trip through TOML", "[triaxial_case]") {
  const TriaxialCase d = default_triaxial_case();
  REQUIRE_NOTHROW(validate(d));
  const std::string text = to_toml(d);
  const TriaxialCase back = parse_triaxial_case(text, "echo.toml");
  CHECK(to_toml(back) == text);
  // Every key is written, so every key gets a line number on reading back.
  CHECK(back.lines.size() == triaxial_parameters().size());
  // Built-in default: the paper-size T1 specimen (Table 1: 70.8 x 138.1 mm), generation cylinder
  // volume x solid fraction / particle volume: 5.437e-4 m^3 x 0.60 / 1.833e-7 m^3 = 1780 spheres.
  const double volume = M_PI * 0.25 * d.specimen.diameter * d.specimen.diameter * d.specimen.height;
  const double r3 = (std::pow(4e-3, 4) - std::pow(3e-3, 4)) / (4 * 1e-3);  // E[r^3] for r uniform in [3, 4] mm
  CHECK(resolved_particle_count(d.specimen) == std::llround(0.60 * volume / (4.0 / 3.0 * M_PI * r3)));
  CHECK(resolved_particle_count(d.specimen) == Approx(1780).margin(2));
  CHECK(d.test.boundary == "ball");
  CHECK(d.test.confining_stress == 50e3);
  // Implicit dashpots at the fraction their stability onset allows (docs/time_step.md); half step at 0.25.
  CHECK(d.run.dashpots == "implicit");
  CHECK(resolved_timestep_fraction(d.run) == 0.65);
  RunParameters half = d.run;
  half.dashpots = "half_step";
  CHECK(resolved_timestep_fraction(half) == 0.25);
  half.timestep_fraction = 0.2;  // a fraction given is used as given
  CHECK(resolved_timestep_fraction(half) == 0.2);
}

TEST_CASE("triaxial case: the shipped default.toml is the built-in case, and T1-ball.toml the same run", "[triaxial_case]") {
  const TriaxialCase file = read_triaxial_case(FLEXMEM_SOURCE_DIR "/cases/default.toml");
  CHECK(to_toml(file) == to_toml(default_triaxial_case()));
  CHECK(to_toml(read_triaxial_case(FLEXMEM_SOURCE_DIR "/cases/T1-ball.toml")) == to_toml(default_triaxial_case()));
  // small.toml: the former built-in case, ~420 spheres, R/r 20, dense, dashpots at the half step at 0.25.
  const TriaxialCase small = read_triaxial_case(FLEXMEM_SOURCE_DIR "/cases/small.toml");
  CHECK(small.run.name == "default-T1-ball");
  CHECK(small.specimen.diameter == 0.044);
  CHECK(small.specimen.preparation == "dense");
  CHECK(small.membrane.ratio == 20.0);
  CHECK(small.run.dashpots == "half_step");
  CHECK(resolved_timestep_fraction(small.run) == 0.25);
}

TEST_CASE("triaxial case: a fraction of 0 is the same run as the dashpots' default given by value", "[triaxial_case]") {
  // 0 means 0.65 with implicit dashpots and 0.25 at the half step: a run made with either value
  // written out is the same run (--reuse takes it, a longer case extends it); another value is not.
  TriaxialCase stored = default_triaxial_case();
  stored.run.timestep_fraction = 0.65;
  TriaxialCase wanted = default_triaxial_case();
  wanted.run.threads = 2;
  CHECK(to_toml(run_identity(stored)) == to_toml(run_identity(wanted)));
  wanted.test.final_axial_strain = 0.2;
  CHECK(extends_case(stored, wanted));
  stored.run.timestep_fraction = 0.6;
  CHECK_FALSE(extends_case(stored, wanted));
  stored.run.dashpots = wanted.run.dashpots = "half_step";
  stored.run.timestep_fraction = 0.25;
  CHECK(extends_case(stored, wanted));
  wanted.run.dashpots = "implicit";  // 0 is 0.65 now: another step
  CHECK_FALSE(extends_case(stored, wanted));
}

TEST_CASE("triaxial case: unknown keys and sections name the key and the line", "[triaxial_case]") {
  std::string e = error_of("[specimen]\ndiameter = 0.05\nfrction = 0.3\n");
  CHECK_THAT(e, Catch::Contains("case.toml:3:") && Catch::Contains("specimen.frction") && Catch::Contains("friction"));
  e = error_of("[run]\nname = \"x\"\n\n[specimens]\nheight = 0.1\n");
  CHECK_THAT(e, Catch::Contains("case.toml:4:") && Catch::Contains("[specimens]"));
  e = error_of("seed = 3\n");
  CHECK_THAT(e, Catch::Contains("case.toml:1:") && Catch::Contains("'seed'"));
  e = error_of("[membrane.contact]\nfriction = 0.1\n");
  CHECK_THAT(e, Catch::Contains("case.toml:1:") && Catch::Contains("membrane.contact"));
}

TEST_CASE("triaxial case: out-of-range and wrongly typed values", "[triaxial_case]") {
  std::string e = error_of("[test]\n\n\nconfining_stress = -5.0\n");
  CHECK_THAT(e, Catch::Contains("case.toml:4:") && Catch::Contains("test.confining_stress = -5") &&
                    Catch::Contains("(0, 100000000]") && Catch::Contains("Pa"));
  e = error_of("[specimen]\nfriction = -0.1\n");
  CHECK_THAT(e, Catch::Contains("case.toml:2:") && Catch::Contains("specimen.friction = -0.1") && Catch::Contains("[0, 10]"));
  e = error_of("[specimen]\nparticle_count = 1.5\n");
  CHECK_THAT(e, Catch::Contains("case.toml:2:") && Catch::Contains("must be an integer"));
  e = error_of("[test]\nboundary = \"shell\"\n");
  CHECK_THAT(e, Catch::Contains("case.toml:2:") && Catch::Contains("\"rigid\", \"ball\", \"fem\""));
  e = error_of("[output]\nsnapshot_strains = [0.0, 0.1, 0.9]\n");
  CHECK_THAT(e, Catch::Contains("case.toml:2:") && Catch::Contains("0.9"));
  e = error_of("[membrane]\nauto_density = 1\n");
  CHECK_THAT(e, Catch::Contains("true or false"));
  e = error_of("[run]\nname = \"unterminated\n");
  CHECK_THAT(e, Catch::Contains("case.toml:2:") && Catch::Contains("syntax"));
  CHECK(error_of("[test]\nconfining_stress = 100000\n").empty());  // an integer is a number
}

TEST_CASE("triaxial case: inconsistent physics and geometry", "[triaxial_case]") {
  // nu > 1/3 cannot be represented by the pair bonds alone (Eq. 25: Ks < 0): the area term takes it
  // (auto), "off" is refused; the ball membrane takes nu < 0.5, "on" is refused for the FEM membrane.
  CHECK(error_of("[membrane]\npoisson = 0.45\n").empty());
  std::string e = error_of("[membrane]\npoisson = 0.45\narea_term = \"off\"\n");
  CHECK_THAT(e, Catch::Contains("membrane.area_term = off with poisson = 0.45") && Catch::Contains("1/3"));
  CHECK_THAT(error_of("[membrane]\npoisson = 0.5\n"), Catch::Contains("membrane.poisson") && Catch::Contains("(-1, 0.5)"));
  CHECK_THAT(error_of("[test]\nboundary = \"fem\"\n[membrane]\narea_term = \"on\"\n"),
             Catch::Contains("membrane.area_term") && Catch::Contains("only the ball membrane"));
  CHECK_THAT(error_of("[membrane]\narea_term = \"maybe\"\n"), Catch::Contains("membrane.area_term"));
  // Plate bending exists for the FEM membrane only; a non-boolean is refused with the key.
  CHECK(error_of("[test]\nboundary = \"fem\"\n[membrane]\nbending = true\n").empty());
  CHECK_THAT(error_of("[membrane]\nbending = true\n"),
             Catch::Contains("membrane.bending = true") && Catch::Contains("test.boundary = \"ball\"") && Catch::Contains("only the FEM membrane"));
  CHECK_THAT(error_of("[test]\nboundary = \"rigid\"\n[membrane]\nbending = true\n"), Catch::Contains("membrane.bending"));
  // Implicit dashpots with every boundary: the FEM membrane's contacts join the sweep too.
  CHECK(error_of("[run]\ndashpots = \"implicit\"\n").empty());
  CHECK(error_of("[run]\ndashpots = \"implicit\"\n[test]\nboundary = \"rigid\"\n").empty());
  CHECK(error_of("[run]\ndashpots = \"implicit\"\n[test]\nboundary = \"fem\"\n").empty());  // its contacts join the sweep
  CHECK_THAT(error_of("[run]\ndashpots = \"explicit\"\n"), Catch::Contains("run.dashpots") && Catch::Contains("\"implicit\", \"half_step\""));
  // The cylinder servo's integral term: real roots need integral_steps >= 4 / relaxation (dem/walls.hpp), 4 / 0.3 = 13.33.
  CHECK_THAT(error_of("[walls]\ncylinder_servo_integral_steps = 10\n"),
             Catch::Contains("walls.cylinder_servo_integral_steps = 10") && Catch::Contains("4 / consolidation.servo_relaxation = 13.33"));
  CHECK(error_of("[walls]\ncylinder_servo_integral_steps = 14\n").empty());
  CHECK(error_of("[walls]\ncylinder_servo_integral_steps = 0\n").empty());
  CHECK_THAT(error_of("[walls]\ncylinder_servo_integral_steps = 20\n[consolidation]\nservo_relaxation = 0.1\n"),
             Catch::Contains("= 40 steps"));
  CHECK_THAT(error_of("[test]\nboundary = \"fem\"\n[membrane]\nbending = 1\n"),
             Catch::Contains("membrane.bending") && Catch::Contains("true or false"));
  // A comparison's template: bending goes to the FEM boundary alone, every boundary's case is checked.
  const std::vector<std::string> all{"rigid", "ball", "fem"};
  const TriaxialCase bent = parse_triaxial_case("[membrane]\nbending = true\n", "case.toml", {}, all);
  CHECK(bent.membrane.bending);
  CHECK(boundary_case(bent, "fem").membrane.bending);
  CHECK(boundary_case(bent, "fem").test.boundary == "fem");
  CHECK_FALSE(boundary_case(bent, "ball").membrane.bending);
  CHECK_FALSE(boundary_case(bent, "rigid").membrane.bending);
  CHECK_THROWS_WITH(parse_triaxial_case("[membrane]\narea_term = \"on\"\n", "case.toml", {}, {"ball", "fem"}),
                    Catch::Contains("comparison's fem boundary") && Catch::Contains("membrane.area_term"));
  CHECK_NOTHROW(parse_triaxial_case("[membrane]\narea_term = \"on\"\n", "case.toml", {}, {"ball"}));
  CHECK(error_of("[test]\nboundary = \"rigid\"\n[membrane]\npoisson = 0.45\n").empty());
  CHECK(error_of("[test]\nboundary = \"fem\"\n[membrane]\npoisson = 0.5\n").empty());  // the FEM membrane takes nearly incompressible latex
  CHECK_THAT(error_of("[membrane]\npoisson = 0.6\n"), Catch::Contains("membrane.poisson") && Catch::Contains("(-1, 0.5]"));
  // Membrane balls as large as the particles.
  e = error_of("[membrane]\nball_radius = 3.5e-3\n");
  CHECK_THAT(e, Catch::Contains("case.toml:2:") && Catch::Contains("membrane ball radius") && Catch::Contains("radius_min"));
  // Platens closer than two particle layers.
  e = error_of("[specimen]\nheight = 0.01\n");
  CHECK_THAT(e, Catch::Contains("case.toml:2:") && Catch::Contains("specimen.height") && Catch::Contains("overlap"));
  e = error_of("[specimen]\nradius_min = 5e-3\n");
  CHECK_THAT(e, Catch::Contains("radius_min") && Catch::Contains("radius_max"));
  e = error_of("[specimen]\nparticle_count = 5000\n");  // 5000 x 1.83e-7 m^3 of spheres in a 5.44e-4 m^3 cylinder: solid fraction 1.7
  CHECK_THAT(e, Catch::Contains("case.toml:2:") && Catch::Contains("porosity"));
}

TEST_CASE("triaxial case: paper cases follow Tables 1-3 and the paper errata", "[triaxial_case]") {
  const std::string dir = FLEXMEM_SOURCE_DIR "/cases/";
  const double stress[] = {50e3, 100e3, 200e3};
  for (int t = 1; t <= 3; ++t) {
    for (const char* b : {"ball", "rigid"}) {
      const TriaxialCase c = read_triaxial_case(dir + "T" + std::to_string(t) + "-" + b + ".toml");
      CHECK(c.test.boundary == b);
      CHECK(c.test.confining_stress == stress[t - 1]);
      CHECK(c.test.final_axial_strain == 0.16);
      CHECK(c.specimen.diameter == (t == 2 ? 0.0707 : 0.0708));  // Table 1
      CHECK(0.5 * (c.specimen.radius_min + c.specimen.radius_max) == Approx(3.5e-3));  // docs/paper_errata.md
      CHECK(membrane_radius(c) / membrane_ball_radius(c) == Approx(35.0));  // docs/paper_errata.md: R/r 35-100
      const auto n = resolved_particle_count(c.specimen);
      CHECK(n > 1500);  // "about 2000 specimen particles"
      CHECK(n < 2400);
    }
  }
  // Table 3 (N/m, docs/paper_errata.md): Eq. 25 with E = 1.25 MPa, nu = 0.2 and the case thickness.
  const double kn[] = {270.63, 541.27, 902.11}, ks[] = {90.21, 180.42, 300.70};
  for (int m = 1; m <= 3; ++m) {
    const TriaxialCase c = read_triaxial_case(dir + "M" + std::to_string(m) + ".toml");
    const auto& mb = c.membrane;
    CHECK(flexmem::dem::normal_stiffness(mb.young_modulus, mb.poisson, mb.thickness) == Approx(kn[m - 1]).epsilon(2e-5));
    CHECK(flexmem::dem::shear_stiffness(mb.young_modulus, mb.poisson, mb.thickness) == Approx(ks[m - 1]).epsilon(5e-5));
    CHECK(c.test.boundary == "ball");
  }
}

TEST_CASE("triaxial case: a base file gives the keys a file does not set, errors name the file they are in", "[triaxial_case]") {
  const auto dir = fresh_dir("case-base-files");
  std::filesystem::create_directories(dir);
  auto write = [&](const char* name, const std::string& text) { std::ofstream(dir / name) << text; };
  write("base.toml", "[test]\nconfining_stress = 100000\n\n[membrane]\nthickness = 0.6e-3\npoisson = 0.3\n");
  write("child.toml", "base = \"base.toml\"\n\n[membrane]\nthickness = 1.0e-3\n");
  write("grandchild.toml", "base = \"child.toml\"\n[run]\nname = \"g\"\n");
  const TriaxialCase g = read_triaxial_case(dir / "grandchild.toml");
  CHECK(g.test.confining_stress == 100e3);   // from base.toml
  CHECK(g.membrane.thickness == 1.0e-3);     // child.toml replaces base.toml's 0.6e-3
  CHECK(g.membrane.poisson == 0.3);          // the rest of base.toml's [membrane] stays
  CHECK(g.run.name == "g");
  CHECK(g.specimen.diameter == TriaxialCase{}.specimen.diameter);  // set nowhere: the key's default
  CHECK(g.lines.at("test.confining_stress").file == (dir / "base.toml").string());
  CHECK(g.lines.at("test.confining_stress").line == 2);
  // A bad value in the base is reported at the base file's line, also when read through the child.
  write("bad_base.toml", "[specimen]\n\nfriction = -1\n");
  write("bad_child.toml", "base = \"bad_base.toml\"\n");
  std::string e;
  try {
    read_triaxial_case(dir / "bad_child.toml");
  } catch (const flexmem::Error& x) {
    e = x.what();
  }
  CHECK_THAT(e, Catch::Contains("bad_base.toml:3:") && Catch::Contains("specimen.friction = -1"));
  // A missing base, a base that is not a string and a cycle are errors naming the file.
  auto error_reading = [&](const char* name) {
    try {
      read_triaxial_case(dir / name);
    } catch (const flexmem::Error& x) {
      return std::string(x.what());
    }
    return std::string();
  };
  write("missing.toml", "base = \"nowhere.toml\"\n");
  CHECK_THAT(error_reading("missing.toml"), Catch::Contains("missing.toml:1:") && Catch::Contains("nowhere.toml") &&
                                                Catch::Contains("does not exist"));
  write("number.toml", "base = 3\n");
  CHECK_THAT(error_reading("number.toml"), Catch::Contains("number.toml:1:") && Catch::Contains("base must be"));
  write("a.toml", "base = \"b.toml\"\n");
  write("b.toml", "base = \"a.toml\"\n");
  CHECK_THAT(error_reading("a.toml"), Catch::Contains("cycle"));
  write("self.toml", "base = \"self.toml\"\n");
  CHECK_THAT(error_reading("self.toml"), Catch::Contains("cycle"));
  // A --set goes over the base and the file alike.
  const TriaxialCase s = read_triaxial_case(dir / "grandchild.toml", {{"membrane.poisson", "0.25"}});
  CHECK(s.membrane.poisson == 0.25);
}

TEST_CASE("triaxial case: the paper cases are one base file per test with the boundary as the only change", "[triaxial_case]") {
  const std::string dir = FLEXMEM_SOURCE_DIR "/cases/";
  for (const char* t : {"T1", "T2", "T3"}) {
    const TriaxialCase base = read_triaxial_case(dir + t + ".toml");
    for (const char* b : {"ball", "fem", "rigid"}) {
      TriaxialCase c = read_triaxial_case(dir + t + "-" + b + ".toml");
      CHECK(c.test.boundary == b);
      CHECK(c.run.name == std::string(t) + "-" + b);
      c.test.boundary = base.test.boundary;
      c.run.name = base.run.name;
      CHECK(to_toml(c) == to_toml(base));  // nothing else differs from the test's base file
    }
  }
}

TEST_CASE("triaxial case: quick variant keeps porosity, radii and membrane balls", "[triaxial_case]") {
  const TriaxialCase c = read_triaxial_case(FLEXMEM_SOURCE_DIR "/cases/T1-ball.toml");
  const TriaxialCase q = quick_variant(c);
  REQUIRE_NOTHROW(validate(q));
  CHECK(resolved_particle_count(q.specimen) == Approx(150).margin(3));
  CHECK(generation_porosity(q.specimen) == Approx(generation_porosity(c.specimen)).margin(0.01));
  CHECK(q.specimen.height / q.specimen.diameter == Approx(c.specimen.height / c.specimen.diameter));
  CHECK(membrane_ball_radius(q) == Approx(membrane_ball_radius(c)));
  CHECK(q.test.final_axial_strain <= 0.03);
}

TEST_CASE("triaxial case: cases/README.md documents every key", "[triaxial_case]") {
  const std::string readme = slurp(FLEXMEM_SOURCE_DIR "/cases/README.md");
  REQUIRE(!readme.empty());
  for (const Parameter& p : triaxial_parameters()) {
    INFO(p.key);
    CHECK(readme.find("`" + p.key + "`") != std::string::npos);
    CHECK(readme.find(p.doc) != std::string::npos);
  }
}
