// scenario_worker --name NAME [--domain N] [--participant XML] [--secure DIR] [--run-dir DIR]: runs
// the designs on test scenarios that a sweep (wadc reproduce --workers) sends over DDS, on this
// host or any other that reaches the domain (docs/reproduce.md, "Workers").
#include <unistd.h>

#include <filesystem>

#include "comm/stop_signal.hpp"
#include "process/process_options.hpp"
#include "process/run_app.hpp"
#include "scenario_worker/scenario_run_service.hpp"

namespace {

// A temporary run folder goes when the worker does, however it ends.
struct TemporaryDir {
  std::string path;
  ~TemporaryDir() {
    std::error_code ignored;
    if (!path.empty()) std::filesystem::remove_all(path, ignored);
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"scenario_worker: runs a sweep's designs on its test scenarios, over DDS"};
  std::string name = "worker-1", participant, run_dir;
  wadc::scenario_worker::ScenarioServiceOptions options;
  app.add_option("--name", name, "this worker's name on the DDS domain (unique there)")
      ->capture_default_str();
  app.add_option("--domain", options.domain_id, "DDS domain of the sweep")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option(
         "--participant", participant,
         "Fast DDS participant profile file (default: scenarios/qos/participant-loopback.xml)")
      ->check(CLI::ExistingFile);
  wadc::process::AddSecureOption(app, &options.security_dir);
  app.add_option("--run-dir", run_dir,
                 "folder for the scenario and case files it runs (default: a temporary one)");
  app.add_option("--startup-timeout", options.startup_timeout_s,
                 "wall-clock seconds to wait for a sweep")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.callback([&] {
    options.profile_files = wadc::scenario_worker::ScenarioServiceProfileFiles(participant);
    TemporaryDir temporary;
    if (run_dir.empty()) {
      run_dir = (std::filesystem::temp_directory_path() /
                 ("wadc-" + name + "-" + std::to_string(getpid())))
                    .string();
      temporary.path = run_dir;
    }
    wadc::comm::InstallStopHandlers();
    wadc::scenario_worker::RunScenarioWorker(name, run_dir, options);
  });
  return wadc::process::RunApp(app, argc, argv);
}
