#pragma once
// The radius-ratio study (paper §4.6, Fig. 5): every (poisson, ratio, model, load) case solved
// statically on the hex lattice, written as DIR/convergence.csv, plotted by
// scripts/plot_convergence.py into DIR/convergence.png.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "verification/load_cases.hpp"

namespace flexmem::verification {

struct ConvergenceStudy {
  std::vector<double> ratios = {10, 15, 20, 25, 30, 35, 40, 50, 60, 70, 80, 90, 100};
  std::vector<MembraneModel> models = {MembraneModel::ball, MembraneModel::fem};
  std::vector<VerificationLoad> loads = {VerificationLoad::tension};
  std::vector<double> poissons;  // Poisson ratios to run (empty: base.poisson only)
  VerificationCase base;  // geometry, material, loads, bond length, end-bond factor, area term
  bool plot = true;
};

// The relative error of the Poisson effect of one result (see convergence_csv); NaN where its
// closed form is 0 (nu = 0) or the load has none (clamped pressure).
double lateral_rel_error(const VerificationResult& result);

// `--set key=value` on the study's base case (verification/case_keys.hpp); load, model and ratio
// are the study's own axes (--loads, --models, --ratios) and are refused here.
void apply_base_overrides(ConvergenceStudy& study, const std::vector<std::string>& texts);

// --quick: ratios 10, 15, 20 unless ratios were given explicitly.
std::vector<double> quick_ratios();

struct ConvergenceRow {
  double ratio = 0.0;
  double poisson = 0.0;
  MembraneModel model{};
  VerificationLoad load{};
  VerificationResult result;  // mesh and fields dropped to keep memory small
};

// Columns: ratio,actual_ratio,nodes,model,load,numeric,analytic,rel_error,analytic_nominal,
// rel_error_nominal,seconds,poisson,area_term,lateral_rel_error (the Poisson effect: tension's
// mid-height radial displacement vs -nu eps_z R, pressure's elongation vs -nu p R H / (E t);
// empty where its closed form is 0).
std::string convergence_csv(const std::vector<ConvergenceRow>& rows);

// Runs the study, calling `progress` after each case; writes DIR/convergence.csv and
// DIR/study_case.txt (the resolved base case, every key) atomically and, if plot, DIR/convergence.png through the plot script. Throws flexmem::Error.
std::vector<ConvergenceRow> run_convergence_study(const ConvergenceStudy& study, const std::filesystem::path& dir,
                                                  const std::function<void(const ConvergenceRow&)>& progress);

// Runs scripts/plot_convergence.py CSV PNG with /usr/bin/python3; throws flexmem::Error on failure.
void plot_convergence(const std::filesystem::path& csv, const std::filesystem::path& png);

}  // namespace flexmem::verification
