// The child processes of one launch: started in a process group of their own (Ctrl-C reaches
// the launcher, which stops them in order), output to log files, reaped and stopped.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace wadc::cli {

class ProcessGroup {
 public:
  struct Exit {
    std::string name;
    int code = 0;  // exit code, or 128 + signal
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
  // Exit codes of every child that ended, by name.
  const std::vector<Exit>& exits() const { return exits_; }
  // SIGTERM to every running child, SIGKILL to those still there after `grace_s`.
  void StopAll(double grace_s);

 private:
  struct Child {
    std::string name;
    pid_t pid = -1;
    bool running = false;
  };
  std::vector<Child> children_;
  std::vector<Exit> exits_;
  pid_t group_ = 0;
};

}  // namespace wadc::cli
