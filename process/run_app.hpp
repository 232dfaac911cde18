// How every wadc-dds program ends: the error an action threw becomes a message and an exit
// code (README, "Exit codes"), the same for the `wadc` command and every process.
#pragma once

#include <CLI/CLI.hpp>

namespace wadc::process {

// Parses and runs; maps errors to exit codes (2 input, 3 numerical, 4 communication or other).
int RunApp(CLI::App& app, int argc, char** argv);

// A command that already reported its outcome and ends with this exit code.
struct ExitWith {
  int code;
};

}  // namespace wadc::process
