// `flexmem convergence`: the radius-ratio study (Fig. 5 done right): convergence.csv + .png.
#include <cstdio>
#include <memory>

#include "apps/commands.hpp"
#include "verification/convergence_study.hpp"

namespace flexmem::apps {
namespace {

struct ConvergenceOptions {
  verification::ConvergenceStudy study;
  std::vector<double> ratios, poissons;
  std::vector<std::string> models = {"ball", "fem"}, loads = {"tension"};
  std::string bond_length = "lattice", end_bonds = "full", restraint = "auto", area_term = "auto";
  std::vector<std::string> set;
  bool quick = false, no_plot = false;
  std::string out;
};

void run(ConvergenceOptions o) {
  if (!o.ratios.empty()) {
    o.study.ratios = o.ratios;
  } else if (o.quick) {
    o.study.ratios = verification::quick_ratios();
  }
  o.study.models.clear();
  for (const auto& m : o.models) o.study.models.push_back(verification::parse_membrane_model(m));
  o.study.loads.clear();
  for (const auto& l : o.loads) o.study.loads.push_back(verification::parse_verification_load(l));
  o.study.base.bond_length = verification::parse_bond_length(o.bond_length);
  o.study.base.end_bond_factor = o.end_bonds == "full" ? 1.0 : 0.5;
  o.study.base.restraint = verification::parse_restraint(o.restraint);
  o.study.base.area_term = dem::parse_area_term_mode(o.area_term, "area-term");
  o.study.poissons = o.poissons;
  verification::apply_base_overrides(o.study, o.set);
  o.study.plot = !o.no_plot;
  std::printf("%7s %8s %9s %8s %6s %4s %-17s %13s %11s %11s %11s %8s\n", "poisson", "ratio", "actual", "nodes", "model",
              "area", "load", "numeric", "rel_error", "rel_nominal", "rel_lateral", "seconds");
  double total = 0.0;
  verification::run_convergence_study(o.study, o.out, [&total](const verification::ConvergenceRow& r) {
    total += r.result.seconds;
    std::printf("%7.4g %8.4g %9.5g %8d %6s %4s %-17s %13.6e %+11.3e %+11.3e %+11.3e %8.3f\n", r.poisson, r.ratio,
                r.result.actual_ratio, r.result.nodes, verification::to_string(r.model).c_str(),
                r.result.area_term ? "on" : "off", verification::to_string(r.load).c_str(), r.result.numeric,
                r.result.rel_error, r.result.rel_error_nominal, verification::lateral_rel_error(r.result),
                r.result.seconds);
    std::fflush(stdout);
  });
  std::printf("total %.2f s; wrote %s/convergence.csv%s\n", total, o.out.c_str(), o.no_plot ? "" : " and convergence.png");
}

}  // namespace

void add_convergence_command(CLI::App& app) {
  auto o = std::make_shared<ConvergenceOptions>();
  CLI::App* cmd = app.add_subcommand("convergence", "Radius-ratio study: error vs R/r for each model (Fig. 5)");
  cmd->add_option("--ratios", o->ratios, "comma-separated R/r (default 10,15,20,25,30,35,40,50,60,70,80,90,100)")
      ->delimiter(',');
  cmd->add_option("--models", o->models, "comma-separated: ball, fem, shell")
      ->delimiter(',')
      ->check(CLI::IsMember({"ball", "fem", "shell"}))
      ->capture_default_str();
  cmd->add_option("--loads", o->loads, "comma-separated: tension, pressure, clamped-pressure")
      ->delimiter(',')
      ->check(CLI::IsMember({"tension", "pressure", "clamped-pressure"}))
      ->capture_default_str();
  cmd->add_flag("--quick", o->quick, "small ratios only (10, 15, 20) for tests");
  cmd->add_option("--radius", o->study.base.cylinder.radius, "cylinder radius R [m]")->capture_default_str();
  cmd->add_option("--height", o->study.base.cylinder.height, "cylinder height H [m]")->capture_default_str();
  cmd->add_option("--youngs", o->study.base.youngs, "Young's modulus E [Pa]")->capture_default_str();
  cmd->add_option("--poisson", o->poissons, "comma-separated Poisson ratios, each a full study (default 0.2)")
      ->delimiter(',');
  cmd->add_option("--thickness", o->study.base.thickness, "membrane thickness t [m]")->capture_default_str();
  cmd->add_option("--force", o->study.base.force, "axial force F [N]")->capture_default_str();
  cmd->add_option("--pressure", o->study.base.pressure, "internal pressure p [Pa]")->capture_default_str();
  cmd->add_option("--bond-length", o->bond_length, "lattice | nominal")
      ->check(CLI::IsMember({"lattice", "nominal"}))
      ->capture_default_str();
  cmd->add_option("--end-bonds", o->end_bonds, "half | full")->check(CLI::IsMember({"half", "full"}))->capture_default_str();
  cmd->add_option("--area-term", o->area_term, "ball model: auto (on for nu > 1/3 or a non-hex lattice) | on | off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  cmd->add_option("--restraint", o->restraint, "auto | symmetry | minimal")
      ->check(CLI::IsMember({"auto", "symmetry", "minimal"}))
      ->capture_default_str();
  cmd->add_option("--set", o->set, "override one key of the base case after the options above: --set thickness=0.6e-3 "
                                    "(repeatable; keys in README.md)")
      ->take_all()
      ->allow_extra_args(false);
  cmd->add_flag("--no-plot", o->no_plot, "write the CSV only");
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->callback([o] { run(*o); });
}

}  // namespace flexmem::apps
