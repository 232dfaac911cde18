#include "cli/process_group.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace wadc::cli {

ProcessGroup::~ProcessGroup() {
  if (running() > 0) StopAll(2.0);
}

void ProcessGroup::Start(const std::string& name, const std::vector<std::string>& argv,
                         const std::string& log_file) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_file.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, group_);  // 0: the first child leads a new group
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, argv[0].c_str(), &actions, &attributes, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (error != 0) {
    throw std::runtime_error("could not start " + argv[0] + ": " + std::strerror(error));
  }
  if (group_ == 0) group_ = pid;
  children_.push_back({name, pid, true});
}

std::vector<ProcessGroup::Exit> ProcessGroup::Reap() {
  std::vector<Exit> exits;
  for (Child& c : children_) {
    if (!c.running) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) != c.pid) continue;
    c.running = false;
    if (WIFSIGNALED(status)) {
      exits.push_back({c.name, 128 + WTERMSIG(status), true});
    } else {
      exits.push_back({c.name, WEXITSTATUS(status), false});
    }
    exits_.push_back(exits.back());
  }
  return exits;
}

bool ProcessGroup::Running(const std::string& name) const {
  return std::any_of(children_.begin(), children_.end(),
                     [&](const Child& c) { return c.name == name && c.running; });
}

int ProcessGroup::running() const {
  return static_cast<int>(
      std::count_if(children_.begin(), children_.end(), [](const Child& c) { return c.running; }));
}

void ProcessGroup::StopAll(double grace_s) {
  for (const Child& c : children_) {
    if (c.running) kill(c.pid, SIGTERM);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (running() > 0 && std::chrono::steady_clock::now() < deadline) {
    for (const Exit& e : Reap()) spdlog::info("launch: {} stopped ({})", e.name, e.code);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (Child& c : children_) {
    if (!c.running) continue;
    spdlog::warn("launch: {} did not stop within {} s: killed", c.name, grace_s);
    kill(c.pid, SIGKILL);
    waitpid(c.pid, nullptr, 0);
    c.running = false;
    exits_.push_back({c.name, 128 + SIGKILL, true});
  }
}

}  // namespace wadc::cli
