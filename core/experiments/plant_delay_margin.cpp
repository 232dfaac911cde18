#include "core/experiments/plant_delay_margin.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/control/structured_gain.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/case.hpp"
#include "core/simulation/scenario.hpp"
#include "core/simulation/simulation.hpp"

namespace wadc {
namespace {

constexpr double kHorizonS = 30.0;
constexpr double kImpulseStartS = 1.0;
constexpr double kImpulseAmplitude = 0.1;  // rad/s, standard deviation of each SG's kick
constexpr double kWindowS = 5.0;

// The largest value of `deviation` at the steps with lo < t <= hi, NaN when there are none.
double WindowMax(const std::vector<double>& time_s, const std::vector<double>& deviation, double lo,
                 double hi) {
  double out = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t t = 0; t < time_s.size(); ++t) {
    if (time_s[t] > lo && time_s[t] <= hi) {
      out = std::isnan(out) ? deviation[t] : std::max(out, deviation[t]);
    }
  }
  return out;
}

FrequencyEnvelopes Envelopes(const Trajectory& traj) {
  std::vector<double> time_s, deviation;
  const Eigen::VectorXd& f0 = traj.steps.front().bus_frequency_hz;
  for (const PlantOutputs& step : traj.steps) {
    time_s.push_back(step.time_s);
    deviation.push_back((step.bus_frequency_hz - f0).cwiseAbs().maxCoeff());
  }
  const double end = time_s.back();
  return {WindowMax(time_s, deviation, kImpulseStartS, kImpulseStartS + kWindowS),
          WindowMax(time_s, deviation, end - 2 * kWindowS, end - kWindowS),
          WindowMax(time_s, deviation, end - kWindowS, end + 1.0)};
}

PlantProbe RunProbe(const std::string& case_path, const std::string& gain_path, int h,
                    int num_generators, const std::filesystem::path& work_dir) {
  const std::string file = (work_dir / fmt::format("h{:03d}.yaml", h)).string();
  WriteFileAtomically(file, PlantProbeScenarioYaml(case_path, gain_path, h, num_generators));
  const Trajectory traj = Simulate(LoadScenario(file));
  PlantProbe probe{h, traj.failure.empty(), traj.failure, Envelopes(traj)};
  return probe;
}

}  // namespace

DelaySystem GainDelaySystem(const LinearizedCase& design_model, const Eigen::MatrixXd& k) {
  const int num_generators = static_cast<int>(design_model.grid.generators.size());
  const std::vector<ControlNode> nodes = ControlNodes(design_model.grid, k.rows() > num_generators);
  const Eigen::MatrixXd remote = RemoteStateMask(nodes, static_cast<int>(k.cols()));
  return DelayedFeedback(design_model.linear.a, design_model.linear.b, k, remote);
}

std::string PlantProbeScenarioYaml(const std::string& case_path, const std::string& gain_path,
                                   int h, int num_generators) {
  const std::string delay = fmt::format("{:.2f}", h * kControlStepS);
  std::string delays;
  for (int g = 0; g < num_generators; ++g) delays += (g ? ", " : "") + delay;
  return fmt::format(
      "# delay margin probe: every WAMS link {} s late (wadc margin)\n"
      "case: {}\n"
      "plant: {{model: 6th, exciters: paper}}\n"
      "horizon_s: {:g}\n"
      "step_s: {:g}\n"
      "seed: 1\n"
      "gain: {}\n"
      "channel: {{delays_s: [{}]}}\n"
      "disturbances:\n"
      "  - {{type: impulse, channel: speed, generators: all, amplitude: {:g}, random: true, "
      "start_s: {:g}}}\n",
      delay, std::filesystem::absolute(case_path).string(), kHorizonS, kControlStepS,
      std::filesystem::absolute(gain_path).string(), delays, kImpulseAmplitude, kImpulseStartS);
}

PlantDelayMargins PlantMargins(const std::string& case_path, const std::string& gain_path,
                               int max_steps, const std::string& work_dir,
                               const std::function<void(const PlantProbe&)>& progress) {
  const int num_generators = static_cast<int>(LoadCase(case_path).generators.size());
  std::filesystem::create_directories(work_dir);
  ProbeRecords<PlantProbe> probes(
      [&](int h) { return RunProbe(case_path, gain_path, h, num_generators, work_dir); }, progress);
  const DelayMargin envelope =
      BisectMargin([&](int h) { return probes.At(h).envelope(); }, max_steps);
  const DelayMargin decay = BisectMargin([&](int h) { return probes.At(h).decay(); }, max_steps);
  return {envelope, decay, probes.ByDelay()};
}

}  // namespace wadc
