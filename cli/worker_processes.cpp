#include "cli/worker_processes.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <thread>

namespace wadc::cli {

void StartWorkers(ProcessGroup& group, int count,
                  const std::function<std::vector<std::string>(const std::string& name)>& command,
                  const std::string& log_dir) {
  std::filesystem::create_directories(log_dir);
  for (int w = 1; w <= count; ++w) {
    const std::string name = fmt::format("worker-{}", w);
    group.Start(name, command(name), (std::filesystem::path(log_dir) / (name + ".log")).string());
  }
}

void EndWorkers(ProcessGroup& group, double grace_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (group.running() > 0 && std::chrono::steady_clock::now() < deadline) {
    group.Reap();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  group.StopAll(3.0);
}

}  // namespace wadc::cli
