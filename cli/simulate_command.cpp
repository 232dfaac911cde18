// wadc simulate SCENARIO --out DIR: the nonlinear plant over the scenario's horizon.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/plots.hpp"
#include "comm/wams_profiles.hpp"
#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/simulation/simulation.hpp"
#include "core/stopwatch.hpp"
#include "process/run_report.hpp"

namespace wadc::cli {
namespace {

void RunSimulate(const std::string& scenario_path, const std::string& out_dir, bool plot) {
  const auto t0 = std::chrono::steady_clock::now();
  const Scenario s = comm::LoadRunScenario(scenario_path);
  std::filesystem::create_directories(out_dir);
  spdlog::info("simulating {} ({} s, {} plant) ...", scenario_path, s.horizon_s,
               s.model == ModelOrder::kSixth ? "6th-order" : "4th-order");
  const Trajectory traj = Simulate(s);
  const auto csv = (std::filesystem::path(out_dir) / "trajectory.csv").string();
  WriteTrajectoryCsv(csv, s, traj);
  const double wall = SecondsSince(t0);
  const double reached = traj.steps.back().time_s;
  nlohmann::json summary = {
      {"scenario", scenario_path},
      {"case", s.case_file},
      {"model", s.linear_plant                  ? "linear"
                : s.model == ModelOrder::kSixth ? "6th"
                                                : "4th"},
      {"exciters", s.exciters == ExciterChoice::kPaper ? "paper" : "data"},
      {"gain", s.gain_file},
      {"seed", s.seed},
      {"step_s", s.step_s},
      {"horizon_s", s.horizon_s},
      {"reached_s", reached},
      {"completed", traj.failure.empty()},
      {"failure", traj.failure},
      {"wall_time_s", wall},
      {"measures", process::MetricsJson(Measure(traj, s.grid),
                                        InterAreaModesSeen(traj, LastDisturbanceEnd(s)))},
      {"wams", process::TamperingJson(traj.wams)},
      {"trajectory", "trajectory.csv"}};
  WriteFileAtomically((std::filesystem::path(out_dir) / "summary.json").string(),
                      summary.dump(2) + "\n");
  if (plot) {
    PlotFrequencies(csv, (std::filesystem::path(out_dir) / "frequency.png").string(),
                    std::filesystem::path(scenario_path).filename().string());
  }
  if (!traj.failure.empty()) {
    throw SolverError(
        fmt::format("{} (results up to t = {} s written to {})", traj.failure, reached, csv));
  }
  fmt::print("simulated {} s in {:.3f} s wall; wrote {}, summary.json{}\n", reached, wall, csv,
             plot ? " and frequency.png" : "");
  fmt::print("  {}\n", process::ModeSeenLine(summary["measures"]));
  if (const std::string wams = process::TamperingLine(traj.wams); !wams.empty())
    fmt::print("  {}\n", wams);
}

}  // namespace

void AddSimulateCommand(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("simulate", "time simulation of a scenario on the nonlinear plant");
  static std::string scenario_path, out_dir;
  static bool no_plot = false;
  cmd->add_option("scenario", scenario_path, "scenario file (YAML)")->required();
  cmd->add_option("--out", out_dir, "output folder")->required();
  cmd->add_flag("--no-plot", no_plot, "skip frequency.png");
  cmd->callback([] { RunSimulate(scenario_path, out_dir, !no_plot); });
}

}  // namespace wadc::cli
