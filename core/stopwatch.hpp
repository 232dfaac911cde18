// Wall-clock time on the steady clock: every timeout and elapsed-time figure measures with it.
#pragma once

#include <chrono>

namespace wadc {

using SteadyClock = std::chrono::steady_clock;

inline double SecondsSince(SteadyClock::time_point t0) {
  return std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

}  // namespace wadc
