// `flexmem stiffness`: bond stiffnesses Kn, Ks from (E, nu, t) (Eq. 25) and the check that the
// lattice elasticity summed over a hexagonal cell (Eq. 16) equals plane-stress elasticity (Eq. 22).
#include <cmath>
#include <cstdio>
#include <memory>

#include "apps/commands.hpp"
#include "dem/membrane_stiffness.hpp"

namespace flexmem::apps {
namespace {

struct StiffnessOptions {
  double youngs = 1.25e6;
  double poisson = 0.2;
  double thickness = 3e-4;
  bool json = false;
};

void run(const StiffnessOptions& o) {
  const double kn = dem::normal_stiffness(o.youngs, o.poisson, o.thickness);
  const double ks = dem::shear_stiffness(o.youngs, o.poisson, o.thickness);
  // Any bond length: Kn and Ks do not depend on r; 1 mm is the paper's §4.6 ball radius (docs/paper_errata.md).
  const Eigen::Matrix3d lattice = dem::lattice_elasticity(kn, ks, o.thickness, 2e-3);
  const Eigen::Matrix3d continuum = dem::plane_stress_elasticity(o.youngs, o.poisson);
  const double deviation = (lattice - continuum).cwiseAbs().maxCoeff() / continuum.cwiseAbs().maxCoeff();
  if (o.json) {
    std::printf("{\"normal_stiffness\": %.17g, \"shear_stiffness\": %.17g, \"youngs\": %.17g, \"poisson\": %.17g, "
                "\"thickness\": %.17g, \"lattice_C11\": %.17g, \"lattice_C12\": %.17g, \"lattice_C33\": %.17g, "
                "\"continuum_C11\": %.17g, \"continuum_C12\": %.17g, \"continuum_C33\": %.17g, "
                "\"max_relative_deviation\": %.3g}\n",
                kn, ks, o.youngs, o.poisson, o.thickness, lattice(0, 0), lattice(0, 1), lattice(2, 2), continuum(0, 0),
                continuum(0, 1), continuum(2, 2), deviation);
    return;
  }
  std::printf("normal_stiffness Kn = %.10g N/m   (Eq. 25)\n", kn);
  std::printf("shear_stiffness  Ks = %.10g N/m   (Eq. 25)\n", ks);
  std::printf("lattice elasticity (Eq. 16 summed over 6 bonds) vs plane stress (Eq. 22), Pa:\n");
  std::printf("  C11 %.10g vs %.10g\n  C12 %.10g vs %.10g\n  C22 %.10g vs %.10g\n  C33 %.10g vs %.10g\n",
              lattice(0, 0), continuum(0, 0), lattice(0, 1), continuum(0, 1), lattice(1, 1), continuum(1, 1),
              lattice(2, 2), continuum(2, 2));
  std::printf("  max relative deviation %.3g %s\n", deviation, deviation < 1e-12 ? "(round-off: equivalent)" : "");
}

}  // namespace

void add_stiffness_command(CLI::App& app) {
  auto o = std::make_shared<StiffnessOptions>();
  CLI::App* cmd = app.add_subcommand("stiffness", "Bond stiffnesses Kn, Ks of the ball membrane (Eq. 25) and the "
                                                  "lattice-vs-continuum elasticity check");
  cmd->add_option("--youngs", o->youngs, "Young's modulus E [Pa]")->capture_default_str();
  cmd->add_option("--poisson", o->poisson, "Poisson ratio nu, -1 < nu <= 1/3 for the ball lattice")->capture_default_str();
  cmd->add_option("--thickness", o->thickness, "membrane thickness t [m]")->capture_default_str();
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o] { run(*o); });
}

}  // namespace flexmem::apps
