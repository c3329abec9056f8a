#pragma once
// The small triaxial case of the run tests (a few seconds in Release) and quiet run options.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "triaxial/case.hpp"
#include "triaxial/triaxial.hpp"

namespace flexmem::testing {

// ~260 spheres and ~600 membrane balls, sheared to 1 %: a few seconds.
inline triaxial::TriaxialCase tiny_case(const std::string& boundary) {
  triaxial::TriaxialCase c;  // the keys' defaults (the former small built-in case: dense, R/r 20)
  c.run.name = "tiny-" + boundary;
  c.run.threads = 1;
  c.test.boundary = boundary;
  c.test.final_axial_strain = 0.01;
  c.specimen.diameter = 0.024;
  c.specimen.height = 0.048;
  c.specimen.radius_min = 2.0e-3;
  c.specimen.radius_max = 2.4e-3;
  c.specimen.porosity = 0.45;
  c.consolidation.stress_tolerance = 0.05;
  c.consolidation.growth_steps = 3000;
  c.consolidation.check_interval = 100;
  c.membrane.ball_radius = 1.5e-3;
  c.membrane.extension = 0.003;
  c.settle.min_steps = 200;
  c.settle.max_steps = 6000;
  c.output.strain_interval = 0.002;
  c.output.snapshot_strains = {0.0, 0.01};
  c.output.checkpoint_interval = 0.0;
  c.output.progress_interval = 0.0;
  return c;
}

// The tiny case sheared to `final_axial_strain` only, as a case file DIR/tiny.toml (for the CLI tests).
inline std::filesystem::path write_tiny_case_file(const std::filesystem::path& dir, const std::string& boundary,
                                                  double final_axial_strain) {
  triaxial::TriaxialCase c = tiny_case(boundary);
  c.test.final_axial_strain = final_axial_strain;
  c.output.snapshot_strains = {0.0, final_axial_strain};
  std::filesystem::create_directories(dir);
  const auto file = dir / "tiny.toml";
  std::ofstream(file) << triaxial::to_toml(c);
  return file;
}

inline triaxial::TriaxialOptions quiet(const std::filesystem::path& dir, std::int64_t stop = -1) {
  triaxial::TriaxialOptions o;
  o.out_dir = dir;
  o.quiet = true;
  o.stop_after_steps = stop;
  return o;
}

}  // namespace flexmem::testing
