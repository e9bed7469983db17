// Errors that reach the user as one line.  InputError: the input is wrong (the message names
// the file, line, key or option and says what to fix).  RunError: a run went bad (NaN, a ball
// outside the box...) and the message names the stage, step and particle.
#pragma once

#include <stdexcept>
#include <string>

namespace scarp {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace scarp
