#pragma once
// Files of one verification run in DIR: summary.json, profile.csv, result.h5 + result.xdmf.
// Every file is written to a temporary name and renamed, so a failure leaves no partial file.
#include <filesystem>
#include <string>

#include "verification/load_cases.hpp"

namespace flexmem::verification {

std::string summary_json(const VerificationCase& c, const VerificationResult& r);
std::string profile_csv(const VerificationResult& r);
void write_verification_outputs(const std::filesystem::path& dir, const VerificationCase& c,
                                const VerificationResult& r);

}  // namespace flexmem::verification
