#include "report/sections.hpp"

namespace flexmem::report {

const std::vector<ReportSection>& report_sections() {
  static const std::vector<ReportSection> sections = {
      {"stiffness", "Membrane bond stiffnesses (Table 3, Eq. 25)", stiffness_section},
      {"radius-ratio", "Radius-ratio study (Fig. 5): ball, FEM and shell against closed forms", radius_ratio_section},
      {"clamped-pressure", "Clamped cylinder under pressure against thin-shell theory", clamped_profile_section},
      {"triaxial", "Triaxial tests: rigid wall, bonded-ball and FEM membranes (Figs. 6-14)", triaxial_section},
      {"claims", "The paper's claims, checked", claims_section},
  };
  return sections;
}

}  // namespace flexmem::report
