// What Fast DDS leaves in /dev/shm when a participant dies without deleting itself (killed,
// or its peers closed the port after it): SHM transport ports and data-sharing segments.
#pragma once

namespace wadc::cli {

// Removes zombie ports and segments of any domain (what `fastdds shm clean` does: those whose
// lock no live process holds), port files of domain `domain`'s port range that have no
// `_el` lock file, and data-sharing segments whose writer's process is gone. Call it when no
// process of the domain should be running. Returns how many files it removed.
int RemoveStaleSharedMemory(int domain);

}  // namespace wadc::cli
