#pragma once
// Case keys from Python values, checked like the case file (case_binding.cpp).
#include <string>
#include <utility>
#include <vector>

#include "python/bindings.hpp"
#include "triaxial/case.hpp"

namespace flexmem::python {

// The key's entry in the case table; KeyError listing the known keys of its section otherwise.
const triaxial::Parameter& find_case_key(const std::string& key);
py::object case_value(const triaxial::TriaxialCase& c, const triaxial::Parameter& p);
// Sets every (key, value), then checks the case as a whole; `c` is unchanged on an error
// (KeyError, TypeError or ValueError, each naming the key and the value).
void set_case_values(triaxial::TriaxialCase& c, const std::vector<std::pair<std::string, py::handle>>& values);

}  // namespace flexmem::python
