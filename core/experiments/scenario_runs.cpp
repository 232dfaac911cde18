#include "core/experiments/scenario_runs.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "core/experiments/swing_measures.hpp"
#include "core/seeding.hpp"
#include "core/stopwatch.hpp"

namespace wadc {

Eigen::VectorXd BusFrequencyDeviationHz(const Trajectory& traj, int g, double nominal_hz) {
  Eigen::VectorXd f(static_cast<int>(traj.steps.size()));
  for (int t = 0; t < f.size(); ++t) f(t) = traj.steps[t].bus_frequency_hz(g) - nominal_hz;
  return f;
}

RunMeasures RunDesign(Scenario scenario, const DesignUnderTest& design, double r,
                      int watched_generator, Trajectory* trajectory) {
  const auto start = std::chrono::steady_clock::now();
  scenario.gain =
      design.gain.rows() > 0
          ? design.gain
          : Eigen::MatrixXd::Zero(
                0, kWadcStatesPerGenerator * static_cast<int>(scenario.grid.generators.size()));
  scenario.gain_file = design.gain_file;
  scenario.has_delay_compensator = design.compensator.has_value();
  if (design.compensator) {  // the estimation errors drawn per link and scenario
    scenario.delay_compensator = *design.compensator;
    scenario.delay_compensator.seed = DeriveSeed(design.compensator->seed, scenario.seed);
  }
  Trajectory traj = Simulate(scenario);
  const TrajectoryMetrics m = Measure(traj, scenario.grid);
  RunMeasures out;
  out.completed = traj.failure.empty();
  out.lost_synchronism = traj.lost_synchronism;
  out.reached_s = traj.steps.back().time_s;
  out.state_cost = m.state_cost;
  out.input_cost = r * m.input_cost;
  out.msfd_coi_hz2 = m.msfd_coi_hz2;
  out.peak_coi_hz = m.max_coi_deviation_hz;
  const Eigen::VectorXd f =
      BusFrequencyDeviationHz(traj, watched_generator, scenario.grid.frequency_hz);
  // Over the steps whose input was applied, as Measure averages.
  const Eigen::VectorXd window = f.head(static_cast<int>(traj.inputs.size()));
  out.msfd_bus_hz2 =
      window.size() > 0 ? window.squaredNorm() / static_cast<double>(window.size()) : 0.0;
  out.peak_bus_hz = f.cwiseAbs().maxCoeff();
  Eigen::VectorXd time_s(f.size());
  for (Eigen::Index t = 0; t < f.size(); ++t) time_s(t) = traj.steps[t].time_s;
  out.swing_peak_bus_hz = SwingPeak(time_s, f);
  out.settling_bus_s = out.completed
                           ? SettlingTime(time_s, f, kSettlingBandOfPeak * out.swing_peak_bus_hz)
                           : std::numeric_limits<double>::infinity();
  const std::vector<Mode> seen = InterAreaModesSeen(traj, LastDisturbanceEnd(scenario));
  out.seen_freq_hz = seen.empty() ? std::numeric_limits<double>::quiet_NaN() : seen[0].freq_hz;
  out.seen_damping = seen.empty() ? std::numeric_limits<double>::quiet_NaN() : seen[0].damping;
  out.wall_s = SecondsSince(start);
  if (trajectory) *trajectory = std::move(traj);
  return out;
}

}  // namespace wadc
