// How every wadc-dds program ends: the error an action threw becomes a message and an exit
// code (README, "Exit codes"), the same for the `wadc` command and every process.
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <string>

namespace wadc::process {

// Parses and runs; maps errors to exit codes (2 input, 3 numerical, 4 communication or other).
int RunApp(CLI::App& app, int argc, char** argv);

// A command that already reported its outcome and ends with this exit code.
struct ExitWith {
  int code;
};

// Called once a process's results are written, before its DDS entities are deleted: if
// that teardown has not ended within `limit`, the process says so and exits with 0 at once.
// Fast DDS 2.9 can deadlock there (a reader's timer being unregistered while its event
// thread waits on a lock a receive thread holds, which waits on the event thread: seen in
// grid_sim after an agent was killed and restarted); the launcher would wait forever.
void BoundTeardown(const std::string& process_name, std::chrono::seconds limit);

}  // namespace wadc::process
