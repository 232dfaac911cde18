// The one thread pool of the core: a loop over independent items on several threads.
#pragma once

#include <functional>

namespace wadc {

// Runs fn(0..n-1) on `threads` threads (0: all cores); results must not depend on the split.
// The first exception of any item is rethrown on the calling thread once all have stopped.
void ParallelFor(int n, int threads, const std::function<void(int)>& fn);

}  // namespace wadc
