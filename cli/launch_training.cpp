// wadc launch of a scenario with a `train` section (docs/architecture.md: the trainer collects
// rollouts from the running system):
//   1. statistics_runs lockstep runs over DDS of the linear plant (the design model) under
//      the statistics gain, one random exciter impulse each, through this scenario's links;
//      xi'_t = x_{t+1} - (A - B K) x_t of their trajectories gives W, M3, m4 (eq. 7);
//   2. SGDmax with those statistics, its rollouts answered by `trainer worker` processes;
//   3. the scenario's own run with the trained gain.
// Everything lands in the run folder: train/rollout-<n>/ (each a launch run), train/
// (the trainer's run: curve.csv, K.csv, statistics/), and the final run's files.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cli/launch.hpp"
#include "cli/process_group.hpp"
#include "cli/worker_processes.hpp"
#include "comm/stop_signal.hpp"
#include "core/control/structured_gain.hpp"
#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/learning/channel_statistics.hpp"
#include "core/learning/statistics_file.hpp"
#include "core/learning/training_problem.hpp"
#include "core/learning/training_scenario.hpp"
#include "core/seeding.hpp"
#include "core/simulation/simulation.hpp"
#include "process/permissions.hpp"

namespace wadc::cli {
namespace {

namespace fs = std::filesystem;

// The scenario file as YAML with every path absolute and no train section: the base of the
// scenarios this launch writes for its phases.
YAML::Node AbsoluteScenario(const Scenario& s) {
  YAML::Node n = YAML::Clone(YAML::LoadFile(s.file));
  n.remove("train");
  n["case"] = fs::absolute(s.case_file).string();
  if (!s.gain_file.empty()) n["gain"] = fs::absolute(s.gain_file).string();
  if (!s.channel.qos_file.empty()) n["channel"]["qos"] = fs::absolute(s.channel.qos_file).string();
  if (!s.launch.participant_file.empty()) {
    n["launch"]["participant"] = fs::absolute(s.launch.participant_file).string();
  }
  if (!s.launch.topics_file.empty())
    n["launch"]["topics"] = fs::absolute(s.launch.topics_file).string();
  return n;
}

std::string WriteScenario(const YAML::Node& n, const fs::path& path) {
  fs::create_directories(path.parent_path());
  WriteFileAtomically(path.string(),
                      "# Written by wadc launch (train section) from the scenario it ran.\n" +
                          YAML::Dump(n) + "\n");
  return path.string();
}

// Rollout n: the linear plant from the training's impulse disturbance, under `gain`.
std::string RolloutScenario(const YAML::Node& base, const TrainingScenario& t,
                            const std::string& gain, int n, const fs::path& dir) {
  YAML::Node r = YAML::Clone(base);
  r.remove("operating_point");  // the design's operating point: the training case's
  r["case"] = fs::absolute(t.case_file).string();
  r["plant"] = YAML::Node(YAML::NodeType::Map);
  r["plant"]["model"] = "linear";
  r["horizon_s"] = t.window_s;
  r["step_s"] = t.step_s;
  // A scenario's seed is in [0, 1e9]: the rollout's own stream, apart from the training's.
  r["seed"] = static_cast<int>(
      DeriveSeed(t.sgdmax.seed, kStatisticsSalt + static_cast<std::uint64_t>(n)) % 1000000000);
  r["gain"] = fs::absolute(gain).string();
  YAML::Node impulse;
  impulse["type"] = "impulse";
  impulse["channel"] = "exciter";
  impulse["generators"] = "all";
  impulse["amplitude"] = t.impulse_amplitude_pu;
  impulse["random"] = true;
  impulse["start_s"] = 0.0;
  r["disturbances"] = YAML::Node(YAML::NodeType::Sequence);
  r["disturbances"].push_back(impulse);
  return WriteScenario(r, dir / fmt::format("rollout-{}.yaml", n));
}

// Starts the trainer and its workers, shows the iterations, returns the trainer's code.
int RunTrainer(const Scenario& s, int domain, const fs::path& dir, const fs::path& statistics,
               const std::string& secure) {
  std::vector<std::string> identities = {"trainer"};
  for (int w = 1; w <= s.train.workers; ++w) {
    identities.push_back(process::TrainerWorkerIdentity(fmt::format("worker-{}", w)));
  }
  std::vector<std::string> dds = SecureArguments(secure, identities);
  ProcessGroup group;
  dds.insert(dds.end(), {"--domain", std::to_string(domain)});
  if (!s.launch.participant_file.empty()) {
    dds.insert(dds.end(), {"--participant", fs::absolute(s.launch.participant_file).string()});
  }
  const std::string trainer = ProgramPath("trainer");
  StartWorkers(
      group, s.train.workers,
      [&](const std::string& name) {
        std::vector<std::string> argv = {trainer, "worker", s.train.scenario_file, "--name", name};
        argv.insert(argv.end(), dds.begin(), dds.end());
        return argv;
      },
      (dir / "logs").string());
  std::vector<std::string> argv = {
      trainer,     s.train.scenario_file,           "--out",        dir.string(),
      "--workers", std::to_string(s.train.workers), "--statistics", statistics.string()};
  if (s.train.iterations > 0)
    argv.insert(argv.end(), {"--iterations", std::to_string(s.train.iterations)});
  argv.insert(argv.end(), dds.begin(), dds.end());
  group.Start("trainer", argv, (dir / "logs" / "trainer.log").string());
  int code = -1;
  long shown = 0;
  while (code < 0 && !comm::StopRequested()) {
    for (const ProcessGroup::Exit& e : group.Reap()) {
      if (e.name == "trainer") code = e.code;
    }
    std::ifstream curve(dir / "curve.csv");
    const long lines = std::count(std::istreambuf_iterator<char>(curve), {}, '\n');
    if (lines - 1 >= shown + 10 || (code >= 0 && lines > 1)) {
      shown = lines - 1;
      fmt::print("train: iteration {}\n", shown);
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  EndWorkers(group, 10.0);  // they end when the trainer finishes
  return comm::StopRequested() ? 130 : code;
}

}  // namespace

int RunTrainingLaunch(const LaunchRequest& r, const Scenario& s) {
  const TrainingScenario t = LoadTrainingScenario(s.train.scenario_file);
  const std::string gain = t.statistics_gain.empty() ? t.initial_gain : t.statistics_gain;
  if (gain.empty()) {
    throw InputError(s.file + ": train.scenario: " + t.file +
                     " names no statistics or initial gain to run the rollouts with");
  }
  const int domain = r.domain >= 0 ? r.domain : s.launch.domain_id;
  const fs::path out = r.out, dir = out / "train";
  fs::create_directories(dir / "logs");
  const YAML::Node base = AbsoluteScenario(s);
  const LinearizedCase lc = DesignModel(t);
  const Eigen::MatrixXd k = LoadGain(gain, static_cast<int>(lc.grid.generators.size()),
                                     static_cast<int>(lc.grid.vscs.size()));

  std::vector<Eigen::MatrixXd> runs;
  for (int n = 0; n < s.train.statistics_runs; ++n) {
    fmt::print("train: statistics rollout {}/{} over DDS (linear plant, {} s)\n", n + 1,
               s.train.statistics_runs, t.window_s);
    std::fflush(stdout);
    const fs::path run = dir / fmt::format("rollout-{}", n);
    const int code = RunLaunch(
        {RolloutScenario(base, t, gain, n, dir), run.string(), domain, false, r.secure, ""});
    if (code != 0) return code;
    // From t = 1: the impulse of step 0 is the disturbance, not the channel's doing.
    runs.push_back(PerturbationSamples(
        lc.linear, k, ReadTrajectoryStates((run / "trajectory.csv").string(), lc.grid), 1));
  }
  const fs::path statistics = dir / "statistics-over-dds";
  SaveStatistics(statistics.string(),
                 StatisticsOfRuns(t, static_cast<int>(lc.grid.generators.size()), runs));
  fmt::print("train: statistics of xi' from {} rollouts in {}\n", runs.size(), statistics.string());

  const int code = RunTrainer(s, domain, dir, statistics, r.secure);
  if (code != 0) {
    spdlog::error("launch: the trainer exited with {} (its log: {})", code,
                  (dir / "logs" / "trainer.log").string());
    return code;
  }
  YAML::Node evaluation = YAML::Clone(base);
  evaluation["gain"] = fs::absolute(dir / "K.csv").string();
  fmt::print("train: trained {} into {}; the run with it:\n", t.design, (dir / "K.csv").string());
  std::fflush(stdout);
  return RunLaunch({WriteScenario(evaluation, out / "evaluation.yaml"), out.string(), domain,
                    r.plot, r.secure, ""});
}

}  // namespace wadc::cli
