#pragma once
// The one exception type for bad input or failed runtime work; the CLI maps it to exit code 1.
#include <stdexcept>
#include <string>

namespace flexmem {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace flexmem
