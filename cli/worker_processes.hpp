// The worker processes a command starts on this host to spread its work over DDS: `wadc
// launch`'s trainer workers, `wadc reproduce --workers N`'s scenario workers and the rollout
// workers of its SGDmax trainings. Workers on other hosts are started by hand the same way.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cli/process_group.hpp"

namespace wadc::cli {

// Starts `count` workers named worker-1 ... worker-N, `command(name)` each one's command
// line (argv[0] a path), each logging to log_dir/<name>.log.
void StartWorkers(ProcessGroup& group, int count,
                  const std::function<std::vector<std::string>(const std::string& name)>& command,
                  const std::string& log_dir);

// Workers end by themselves when the side they serve leaves: waits up to `grace_s` for
// that, then stops those still running.
void EndWorkers(ProcessGroup& group, double grace_s);

}  // namespace wadc::cli
