// `flexmem verify`: one static verification case (tension, pressure, clamped-pressure) on one
// membrane model, compared with the analytical solution; writes summary.json, profile.csv,
// result.h5 + result.xdmf into --out.
#include <cstdio>
#include <memory>

#include "apps/commands.hpp"
#include "io/atomic_file.hpp"
#include "verification/case_keys.hpp"
#include "verification/output.hpp"

namespace flexmem::apps {
namespace {

struct VerifyOptions {
  verification::VerificationCase c;
  std::string load = "tension", model = "ball", bond_length = "lattice", end_bonds = "full", restraint = "auto",
              area_term = "auto";
  std::vector<std::string> set;
  std::string out;
};

void run(VerifyOptions o) {
  o.c.load = verification::parse_verification_load(o.load);
  o.c.model = verification::parse_membrane_model(o.model);
  o.c.bond_length = verification::parse_bond_length(o.bond_length);
  o.c.end_bond_factor = o.end_bonds == "full" ? 1.0 : 0.5;
  o.c.restraint = verification::parse_restraint(o.restraint);
  o.c.area_term = dem::parse_area_term_mode(o.area_term, "area-term");
  verification::apply_verification_overrides(o.c, o.set);
  verification::validate(o.c);
  io::ensure_writable_directory(o.out);  // fail before the solve, not after
  const verification::VerificationResult r = verification::run_verification(o.c);
  verification::write_verification_outputs(o.out, o.c, r);
  const char* what = o.c.load == verification::VerificationLoad::tension ? "elongation" : "mid-height radial displacement";
  std::printf("%s, model %s: %d nodes, %d dofs, R/r requested %.4g, actual %.4g\n", verification::to_string(o.c.load).c_str(), verification::to_string(o.c.model).c_str(),
              r.nodes, r.dofs, o.c.cylinder.radius / meshes::requested_ball_radius(o.c.cylinder), r.actual_ratio);
  std::printf("%s: numeric %.10g m\n", what, r.numeric);
  std::printf("  analytic (actual dimensions: H %.6g m, R %.6g m)  %.10g m   rel. error %+.4e\n", r.geometry.height,
              r.geometry.perimeter_radius,
              r.analytic, r.rel_error);
  std::printf("  analytic (nominal: H %.6g m, R %.6g m)            %.10g m   rel. error %+.4e\n", o.c.cylinder.height,
              o.c.cylinder.radius, r.analytic_nominal, r.rel_error_nominal);
  for (const auto& [key, value] : r.extras) std::printf("  %s = %.6g\n", key.c_str(), value);
  std::printf("%.3f s (solve %.3f s); wrote %s/{summary.json, profile.csv, result.h5, result.xdmf}\n", r.seconds,
              r.solve_seconds, o.out.c_str());
}

}  // namespace

void add_verify_command(CLI::App& app) {
  auto o = std::make_shared<VerifyOptions>();
  CLI::App* cmd = app.add_subcommand("verify", "Static verification of a membrane model against analytical solutions");
  cmd->add_option("--load", o->load, "tension | pressure | clamped-pressure")
      ->check(CLI::IsMember({"tension", "pressure", "clamped-pressure"}))
      ->capture_default_str();
  cmd->add_option("--model", o->model, "ball | fem | shell")->check(CLI::IsMember({"ball", "fem", "shell"}))->capture_default_str();
  cmd->add_option("--ratio", o->c.cylinder.ratio, "radius ratio R/r of the hex lattice")->capture_default_str();
  cmd->add_option("--radius", o->c.cylinder.radius, "cylinder radius R [m]")->capture_default_str();
  cmd->add_option("--height", o->c.cylinder.height, "cylinder height H [m]")->capture_default_str();
  cmd->add_option("--youngs", o->c.youngs, "Young's modulus E [Pa]")->capture_default_str();
  cmd->add_option("--poisson", o->c.poisson, "Poisson ratio (ball: < 0.5 with the area term, <= 1/3 without; fem/shell: <= 0.5)")->capture_default_str();
  cmd->add_option("--thickness", o->c.thickness, "membrane thickness t [m]")->capture_default_str();
  cmd->add_option("--force", o->c.force, "axial force F for tension [N]")->capture_default_str();
  cmd->add_option("--pressure", o->c.pressure, "internal pressure p [Pa]")->capture_default_str();
  cmd->add_option("--mesh", o->c.mesh_file, "cylinder surface mesh (.msh) instead of the hex lattice");
  cmd->add_option("--bond-length", o->bond_length, "lattice (equilateral, fitted) | nominal (rows at 2r bonds)")
      ->check(CLI::IsMember({"lattice", "nominal"}))
      ->capture_default_str();
  cmd->add_option("--end-bonds", o->end_bonds, "ball end-ring bonds: full (every edge the same bond) | half")
      ->check(CLI::IsMember({"half", "full"}))
      ->capture_default_str();
  cmd->add_option("--area-term", o->area_term, "ball model: auto (on for nu > 1/3 or a non-hex mesh) | on | off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  cmd->add_option("--restraint", o->restraint, "zero-energy-mode restraints: auto | symmetry | minimal")
      ->check(CLI::IsMember({"auto", "symmetry", "minimal"}))
      ->capture_default_str();
  cmd->add_option("--set", o->set, "override one key after the options above: --set thickness=0.6e-3 (repeatable; keys in README.md)")
      ->take_all()
      ->allow_extra_args(false);
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->callback([o] { run(*o); });
}

}  // namespace flexmem::apps
