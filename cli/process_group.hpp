// The child processes of one launch: started in a process group of their own (Ctrl-C reaches
// the launcher, which stops them in order), output to log files, reaped, stopped, and the
// shared memory a killed one leaves behind removed.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace wadc::cli {

class ProcessGroup {
 public:
  struct Exit {
    std::string name;
    int code = 0;        // exit code, or 128 + signal
    bool signaled = false;
  };

  ProcessGroup() = default;
  ~ProcessGroup();  // stops whatever still runs
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  // Starts `argv` (argv[0] a path) with stdout and stderr appended to `log_file`.
  void Start(const std::string& name, const std::vector<std::string>& argv,
             const std::string& log_file);
  // The children that ended since the last call.
  std::vector<Exit> Reap();
  bool Running(const std::string& name) const;
  int running() const;
  // SIGTERM to every running child, SIGKILL to those still there after `grace_s`.
  void StopAll(double grace_s);
  // Removes the Fast DDS shared-memory files the children left: zombie ports and segments
  // (`fastdds shm clean`) and their data-sharing segments, named after their pids.
  void RemoveLeftoverSharedMemory() const;

 private:
  struct Child {
    std::string name;
    pid_t pid = -1;
    bool running = false;
  };
  std::vector<Child> children_;
  pid_t group_ = 0;
};

}  // namespace wadc::cli
