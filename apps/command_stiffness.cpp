// `flexmem stiffness`: bond stiffnesses Kn, Ks from (E, nu, t) (Eq. 25), the area-term model's
// Kn and area stiffness (docs/area_term.md), and for each the check that the lattice elasticity
// summed over a hexagonal cell (Eq. 16, plus the cell's two area terms) equals plane-stress
// elasticity (Eq. 22).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "apps/commands.hpp"
#include "dem/area_term.hpp"
#include "dem/membrane_stiffness.hpp"

namespace flexmem::apps {
namespace {

struct StiffnessOptions {
  double youngs = 1.25e6;
  double poisson = 0.2;
  double thickness = 3e-4;
  bool json = false;
};

double deviation(const Eigen::Matrix3d& lattice, const Eigen::Matrix3d& continuum) {
  return (lattice - continuum).cwiseAbs().maxCoeff() / continuum.cwiseAbs().maxCoeff();
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void run(const StiffnessOptions& o) {
  dem::membrane_lame(o.youngs, o.poisson, o.thickness);  // validates E, t and -1 < nu < 0.5 for both models
  // Any bond length: the stiffnesses do not depend on r; 1 mm is the paper's §4.6 ball radius (docs/paper_errata.md).
  const double L = 2e-3;
  const Eigen::Matrix3d continuum = dem::plane_stress_elasticity(o.youngs, o.poisson);
  const bool pair_only = o.poisson <= 1.0 / 3.0;  // Eq. 25 has Ks < 0 above
  const double nan = std::nan("");
  const double kn = pair_only ? dem::normal_stiffness(o.youngs, o.poisson, o.thickness) : nan;
  const double ks = pair_only ? dem::shear_stiffness(o.youngs, o.poisson, o.thickness) : nan;
  const Eigen::Matrix3d lattice = pair_only ? dem::lattice_elasticity(kn, ks, o.thickness, L) : Eigen::Matrix3d::Zero();
  const double kn_area = dem::area_model_normal_stiffness(o.youngs, o.poisson, o.thickness);
  const double k_area = dem::area_stiffness(o.youngs, o.poisson, o.thickness);
  const Eigen::Matrix3d area_lattice = dem::lattice_elasticity(kn_area, 0.0, o.thickness, L, 0.0, k_area);
  const double dev = pair_only ? deviation(lattice, continuum) : nan;
  const double dev_area = deviation(area_lattice, continuum);
  if (o.json) {
    std::printf("{\"normal_stiffness\": %s, \"shear_stiffness\": %s, \"youngs\": %.17g, \"poisson\": %.17g, "
                "\"thickness\": %.17g, \"lattice_C11\": %s, \"lattice_C12\": %s, \"lattice_C33\": %s, "
                "\"continuum_C11\": %.17g, \"continuum_C12\": %.17g, \"continuum_C33\": %.17g, "
                "\"max_relative_deviation\": %s, \"area_model_normal_stiffness\": %.17g, \"area_stiffness\": %.17g, "
                "\"area_model_C11\": %.17g, \"area_model_C12\": %.17g, \"area_model_C33\": %.17g, "
                "\"area_model_max_relative_deviation\": %.3g}\n",
                json_number(kn).c_str(), json_number(ks).c_str(), o.youngs, o.poisson, o.thickness,
                json_number(pair_only ? lattice(0, 0) : nan).c_str(), json_number(pair_only ? lattice(0, 1) : nan).c_str(),
                json_number(pair_only ? lattice(2, 2) : nan).c_str(), continuum(0, 0), continuum(0, 1), continuum(2, 2),
                json_number(dev).c_str(), kn_area, k_area,
                area_lattice(0, 0), area_lattice(0, 1), area_lattice(2, 2), dev_area);
    return;
  }
  auto table = [&continuum](const Eigen::Matrix3d& C, double d) {
    std::printf("  C11 %.10g vs %.10g\n  C12 %.10g vs %.10g\n  C22 %.10g vs %.10g\n  C33 %.10g vs %.10g\n", C(0, 0),
                continuum(0, 0), C(0, 1), continuum(0, 1), C(1, 1), continuum(1, 1), C(2, 2), continuum(2, 2));
    std::printf("  max relative deviation %.3g %s\n", d, d < 1e-12 ? "(round-off: equivalent)" : "");
  };
  if (pair_only) {
    std::printf("pair bonds only (area_term = off):\n");
    std::printf("normal_stiffness Kn = %.10g N/m   (Eq. 25)\n", kn);
    std::printf("shear_stiffness  Ks = %.10g N/m   (Eq. 25)\n", ks);
    std::printf("lattice elasticity (Eq. 16 summed over 6 bonds) vs plane stress (Eq. 22), Pa:\n");
    table(lattice, dev);
  } else {
    std::printf("pair bonds only (area_term = off): not possible for nu = %g > 1/3 (Ks < 0 in Eq. 25)\n", o.poisson);
  }
  std::printf("with the area term (area_term = on, docs/area_term.md):\n");
  std::printf("normal_stiffness Kn = %.10g N/m   (interior bond, 4 mu t / sqrt(3); boundary bond: half), Ks = 0\n",
              kn_area);
  std::printf("area_stiffness   kA = %.10g N/m   ((lambda - mu) t, energy kA (A - A0)^2 / (2 A0) per triangle)\n", k_area);
  std::printf("lattice elasticity (6 bonds + 2 area terms per cell) vs plane stress (Eq. 22), Pa:\n");
  table(area_lattice, dev_area);
}

}  // namespace

void add_stiffness_command(CLI::App& app) {
  auto o = std::make_shared<StiffnessOptions>();
  CLI::App* cmd = app.add_subcommand("stiffness", "Bond stiffnesses Kn, Ks of the ball membrane (Eq. 25), the area-term "
                                                  "model's Kn and area stiffness, and the lattice-vs-continuum check");
  cmd->add_option("--youngs", o->youngs, "Young's modulus E [Pa]")->capture_default_str();
  cmd->add_option("--poisson", o->poisson, "Poisson ratio nu, -1 < nu < 0.5 (pair bonds alone: nu <= 1/3)")
      ->capture_default_str();
  cmd->add_option("--thickness", o->thickness, "membrane thickness t [m]")->capture_default_str();
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o] { run(*o); });
}

}  // namespace flexmem::apps
