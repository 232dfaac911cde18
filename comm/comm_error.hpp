// A process that did not hear from the others in time, or heard that one failed: the run's
// communication, not its numbers (core/error.hpp's SolverError, exit 3). Exit 4.
#pragma once

#include <stdexcept>

namespace wadc::comm {

class CommunicationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wadc::comm
