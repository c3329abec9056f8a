#pragma once
// `--set key=value` for the verification commands (verify, convergence): every field of a
// VerificationCase by name, with its unit, allowed range or choices, checked like a case-file key.
#include <functional>
#include <string>
#include <vector>

#include "verification/load_cases.hpp"

namespace flexmem::verification {

struct VerificationKey {
  std::string key;                   // "thickness", "bond_length", ...
  std::string unit;                  // "m", "Pa", "-", "" for words
  std::string doc;                   // one line
  double low = 0.0, high = 0.0;      // numbers: the allowed range
  bool low_open = false;             // (low, high] when true, [low, high] otherwise
  std::vector<std::string> choices;  // words; empty for numbers and paths
  std::function<void(VerificationCase&, double)> set_number;              // numbers
  std::function<void(VerificationCase&, const std::string&)> set_word;    // words and paths
  std::function<std::string(const VerificationCase&)> get;                 // the value as text
};

// Every key, in the order of the verify options.
const std::vector<VerificationKey>& verification_keys();

// Sets `key` to `value` (text as given after '='). Throws flexmem::Error naming the key and the
// value for an unknown key, an unparsable number, a number out of range or a word not allowed.
void set_verification_key(VerificationCase& c, const std::string& key, const std::string& value);

// "key=value" texts in order; each is checked as by set_verification_key.
void apply_verification_overrides(VerificationCase& c, const std::vector<std::string>& texts);

// Every key as "key = value  # unit, doc" lines: the resolved case, written beside a study's results.
std::string verification_case_text(const VerificationCase& c);

}  // namespace flexmem::verification
