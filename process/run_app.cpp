#include "process/run_app.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <thread>

#include "comm/comm_error.hpp"
#include "core/error.hpp"

namespace wadc::process {

int RunApp(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are successes; anything else is bad input on the command line.
    const int code = app.exit(e);
    return code == static_cast<int>(CLI::ExitCodes::Success) ? 0 : 2;
  } catch (const ExitWith& e) {
    return e.code;
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const SolverError& e) {
    spdlog::error("{}", e.what());
    return 3;
  } catch (const comm::CommunicationError& e) {  // a process that did not come or fell silent
    spdlog::error("{}", e.what());
    return 4;
  } catch (const std::exception& e) {  // file system, memory: still a message, not an abort
    spdlog::error("{}", e.what());
    return 4;
  }
  return 0;
}

void BoundTeardown(const std::string& process_name, std::chrono::seconds limit) {
  std::thread([process_name, limit] {
    std::this_thread::sleep_for(limit);
    spdlog::warn(
        "{}: the DDS teardown did not end within {} s (a Fast DDS deadlock); exiting with "
        "the results written",
        process_name, limit.count());
    std::_Exit(0);
  }).detach();
}

}  // namespace wadc::process
