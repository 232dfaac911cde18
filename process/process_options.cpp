#include "process/process_options.hpp"

#include <sched.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"

namespace wadc::process {

void AddProcessOptions(CLI::App& app, ProcessOptions* options) {
  app.add_option("scenario", options->scenario, "scenario YAML (docs/scenario-format.md)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--run-dir", options->run_dir, "folder for this process's results and logs")
      ->capture_default_str();
  app.add_option("--domain", options->domain,
                 "DDS domain id (default: the scenario's launch.domain)")
      ->check(CLI::Range(0, 232));
  app.add_option("--participant", options->participant,
                 "Fast DDS participant profile file for this host (default: the scenario's "
                 "launch.participant)")
      ->check(CLI::ExistingFile);
  AddSecureOption(app, &options->secure);
}

void AddSecureOption(CLI::App& app, std::string* secure_dir) {
  app.add_option("--secure", *secure_dir,
                 "DDS Security: the folder of `wadc security init` (CA, governance, identities); "
                 "this process authenticates as its own name there")
      ->check(CLI::ExistingDirectory);
}

Scenario LoadProcessScenario(const ProcessOptions& options) {
  Scenario s = comm::LoadRunScenario(options.scenario);
  if (options.domain >= 0) s.launch.domain_id = options.domain;
  if (!options.participant.empty()) s.launch.participant_file = options.participant;
  s.launch.security_dir = options.secure;
  std::filesystem::create_directories(options.run_dir);
  comm::InstallStopHandlers();
  return s;
}

void ApplyScheduling(const LaunchOptions& launch, const std::string& process_name) {
  if (launch.fifo_priority <= 0) return;
  sched_param param{};
  param.sched_priority = launch.fifo_priority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) == 0) return;
  spdlog::warn(
      "{}: launch.scheduling: SCHED_FIFO at priority {} refused ({}): running under the "
      "default scheduler (it needs CAP_SYS_NICE or an rtprio limit)",
      process_name, launch.fifo_priority, std::strerror(errno));
}

}  // namespace wadc::process
