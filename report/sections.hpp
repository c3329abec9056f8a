#pragma once
// The report's sections, one file each; report/sections.cpp lists them in page order.
#include <string>

#include "report/report.hpp"

namespace flexmem::report {

std::string stiffness_section(const SectionContext& c);        // Table 3 from Eq. 25
std::string radius_ratio_section(const SectionContext& c);     // Fig. 5: error vs R/r
std::string clamped_profile_section(const SectionContext& c);  // clamped pressure vs thin-shell theory
std::string triaxial_section(const SectionContext& c);         // Figs. 6-14: T1, T2, M1-M3
std::string claims_section(const SectionContext& c);           // the paper's claims, verdicts

}  // namespace flexmem::report
