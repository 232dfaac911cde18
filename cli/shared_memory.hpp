// What Fast DDS leaves in /dev/shm when a participant dies without deleting itself (killed,
// or its peers closed the port after it): SHM transport ports and data-sharing segments.
#pragma once

namespace wadc::cli {

// Removes, for DDS domain `domain`: zombie ports and segments (`fastdds shm clean`), port
// files of the domain's port range that no live listener holds (no `_el` lock file), and
// data-sharing segments whose writer's process is gone. Call it when no process of the
// domain should be running. Returns how many files it removed.
int RemoveStaleSharedMemory(int domain);

}  // namespace wadc::cli
