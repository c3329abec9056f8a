// Table 3: the bond stiffnesses of the three membrane thicknesses from Eq. 25, beside the
// values the paper prints, and the lattice-vs-continuum check (Eq. 16 summed against Eq. 22).
#include <cmath>

#include "dem/membrane_stiffness.hpp"
#include "report/html.hpp"
#include "report/sections.hpp"

namespace flexmem::report {

std::string stiffness_section(const SectionContext& c) {
  const double youngs = 1.25e6, poisson = 0.2;  // §6.1 latex as the paper models it
  struct Printed {
    const char* name;
    double thickness, kn, ks;  // m, N/m, N/m as printed in Table 3 (the table says "Pa")
  };
  const Printed printed[] = {{"M1", 0.3e-3, 270.63, 90.21}, {"M2", 0.6e-3, 541.27, 180.42}, {"M3", 1.0e-3, 902.11, 300.70}};
  std::vector<std::vector<std::string>> rows;
  double worst = 0.0, worst_lattice = 0.0;
  for (const Printed& p : printed) {
    const double kn = dem::normal_stiffness(youngs, poisson, p.thickness);  // Eq. 25
    const double ks = dem::shear_stiffness(youngs, poisson, p.thickness);   // Eq. 25
    const double dn = kn / p.kn - 1.0, ds = ks / p.ks - 1.0;
    worst = std::max({worst, std::abs(dn), std::abs(ds)});
    const Eigen::Matrix3d lattice = dem::lattice_elasticity(kn, ks, p.thickness, 2e-3);
    const Eigen::Matrix3d continuum = dem::plane_stress_elasticity(youngs, poisson);
    const double dev = (lattice - continuum).cwiseAbs().maxCoeff() / continuum.cwiseAbs().maxCoeff();
    worst_lattice = std::max(worst_lattice, dev);
    rows.push_back({p.name, html::number(1e3 * p.thickness, "%.1f"), html::number(kn, "%.2f"), html::number(p.kn, "%.2f"),
                    html::number(100 * dn, "%+.3f %%"), html::number(ks, "%.2f"), html::number(p.ks, "%.2f"),
                    html::number(100 * ds, "%+.3f %%"), html::number(dev, "%.1e")});
  }
  std::string body = "<p>E = 1.25 MPa, &nu; = 0.2 (§6.1). Kn = E t / (&radic;3 (1 &minus; &nu;)), Ks = E t (1 &minus; 3&nu;) / "
                     "(&radic;3 (1 &minus; &nu;&sup2;)) (Eq. 25). The last column sums Eq. 16 over the six bonds of a "
                     "hexagonal cell and compares the lattice elasticity with plane stress (Eq. 22): round-off means "
                     "the lattice is energy-equivalent.</p>\n";
  body += html::table({"membrane", "t (mm)", "Kn (N/m)", "Kn printed", "difference", "Ks (N/m)", "Ks printed", "difference",
                       "lattice vs continuum C"},
                      rows);
  body += "<p>Largest difference from the printed Table 3: " + html::number(100 * worst, "%.3f") +
          " % (the paper rounds to 0.01 N/m and labels the unit Pa; it is N/m). Largest lattice deviation " +
          html::number(worst_lattice, "%.1e") + ".</p>\n";
  body += "<p>Same numbers for one thickness:</p>" + html::command("flexmem stiffness --thickness 0.6e-3") +
          "<p>Made by <code>" + html::escape(c.invocation) + "</code> at commit " + html::escape(c.commit) + ".</p>\n";
  return body;
}

}  // namespace flexmem::report
