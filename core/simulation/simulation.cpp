#include "core/simulation/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "core/analysis/linear_plant.hpp"
#include "core/control/delay_compensator.hpp"
#include "core/control/structured_gain.hpp"
#include "core/control/wams_channel.hpp"
#include "core/error.hpp"
#include "core/io/matrix_io.hpp"

namespace wadc {

Eigen::MatrixXd FullGain(const Scenario& s) {
  const int ng = static_cast<int>(s.grid.generators.size());
  const int nv = static_cast<int>(s.grid.vscs.size());
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(ng + nv, kWadcStatesPerGenerator * ng);
  k.topRows(s.gain.rows()) = s.gain;
  return k;
}

PlantOptions PlantOptionsOf(const Scenario& s) {
  PlantOptions options;
  options.step_s = s.step_s;
  return options;
}

int NumSteps(const Scenario& s) { return static_cast<int>(std::lround(s.horizon_s / s.step_s)); }

std::unique_ptr<Plant> MakePlant(const Scenario& s, Trajectory* traj) {
  traj->model = MakeMachineModel(s.grid, s.power_flow, s.model, s.exciters);
  if (!s.linear_plant) {
    return std::make_unique<NonlinearPlant>(s.grid, s.power_flow, traj->model, s.disturbances,
                                            PlantOptionsOf(s));
  }
  try {
    return std::make_unique<LinearPlant>(
        s.grid, LinearizeCase(s.grid, ModelOrder::kFourth, ExciterChoice::kPaper, s.step_s).linear,
        s.disturbances, PlantOptionsOf(s));
  } catch (const InputError& e) {
    throw InputError(s.file + ": plant.model: linear: " + e.what());
  }
}

bool AdvancePlant(Plant& plant, const Eigen::VectorXd& u, Trajectory* traj) {
  try {
    plant.Step(u);
  } catch (const SynchronismLost& e) {  // the step happened: keep it, then stop
    traj->inputs.push_back(u);
    traj->steps.push_back(plant.outputs());
    traj->failure = e.what();
    traj->lost_synchronism = true;
    return false;
  } catch (const SolverError& e) {
    traj->failure = e.what();
    return false;
  }
  traj->inputs.push_back(u);
  traj->steps.push_back(plant.outputs());
  return true;
}

Trajectory Simulate(const Scenario& s) {
  Trajectory traj;
  const std::unique_ptr<Plant> plant = MakePlant(s, &traj);
  const int ng = traj.model->num_generators();
  const Eigen::MatrixXd k = FullGain(s);
  const int steps = NumSteps(s);
  traj.steps.reserve(steps + 1);
  traj.steps.push_back(plant->outputs());
  // Through the WAMS channel (the same control law as the linear rollouts and the DDS
  // actuators): the scenario's, or an ideal one.
  const ChannelModel links = ScenarioLinks(s);
  WamsChannel channel(ControlNodes(s.grid, true), ReceivingChannel(s, links), ng);
  std::unique_ptr<DelayCompensator> compensator;
  if (s.has_delay_compensator) {
    // The compensator's model is the design model at the scenario's operating point.
    const LinearModel design =
        LinearizeCase(s.grid, ModelOrder::kFourth, ExciterChoice::kPaper, s.step_s).linear;
    compensator = std::make_unique<DelayCompensator>(
        design.a, design.b, k, EstimatedDelaySteps(links, s.delay_compensator));
  }
  for (int t = 0; t < steps; ++t) {
    channel.Publish(plant->outputs().wadc_state);
    const Eigen::VectorXd u =
        compensator ? compensator->Control(channel) : StructuredControl(k, channel);
    if (compensator) compensator->Applied(u);
    if (!AdvancePlant(*plant, u, &traj)) break;
  }
  // Of the links each node's gain row uses, as the agents report theirs.
  for (int l = 0; l < k.rows(); ++l) {
    for (int i : UsedLinks(k.row(l))) traj.wams += channel.node(l).Tampering(i);
  }
  return traj;
}

double CoiFrequencyDeviationHz(const PlantOutputs& step, const Case& grid) {
  double h_omega = 0.0, h = 0.0;
  for (std::size_t i = 0; i < grid.generators.size(); ++i) {
    const double hi = grid.generators[i].h_s;
    h_omega += hi * step.wadc_state(kWadcStatesPerGenerator * static_cast<int>(i) + 1);
    h += hi;
  }
  return h_omega / h / (2.0 * M_PI);
}

TrajectoryMetrics Measure(const Trajectory& traj, const Case& grid) {
  TrajectoryMetrics m;
  const std::size_t steps = traj.inputs.size();
  if (steps == 0) return m;
  for (std::size_t t = 0; t < steps; ++t) {
    m.state_cost += traj.steps[t].wadc_state.squaredNorm();
    m.input_cost += traj.inputs[t].squaredNorm();
    const Eigen::ArrayXd df = traj.steps[t].bus_frequency_hz.array() - grid.frequency_hz;
    m.msfd_hz2 += df.square().mean();
    m.max_frequency_deviation_hz = std::max(m.max_frequency_deviation_hz, df.abs().maxCoeff());
    const double coi = CoiFrequencyDeviationHz(traj.steps[t], grid);
    m.msfd_coi_hz2 += coi * coi;
    m.max_coi_deviation_hz = std::max(m.max_coi_deviation_hz, std::abs(coi));
  }
  const double n = static_cast<double>(steps);
  m.state_cost /= n;
  m.input_cost /= n;
  m.msfd_hz2 /= n;
  m.msfd_coi_hz2 /= n;
  return m;
}

std::vector<Mode> InterAreaModesSeen(const Trajectory& traj, double from_s) {
  constexpr double kSampleS = 0.05, kMinWindowS = 5.0;
  constexpr int kPoles = 24;  // the 15 electromechanical modes of 16 SGs need 30; the
                              // inter-area ones carry most of the frequencies' swing
  if (!traj.failure.empty() || traj.steps.size() < 2) return {};
  const double dt = traj.steps[1].time_s - traj.steps[0].time_s;
  const int every = std::max(1, static_cast<int>(std::lround(kSampleS / dt)));
  std::vector<int> rows;
  for (int k = 0; k < static_cast<int>(traj.steps.size()); k += every) {
    if (traj.steps[k].time_s >= from_s) rows.push_back(k);
  }
  if (rows.size() * every * dt < kMinWindowS) return {};
  Eigen::MatrixXd f(static_cast<int>(rows.size()), traj.steps[0].bus_frequency_hz.size());
  for (int r = 0; r < f.rows(); ++r) f.row(r) = traj.steps[rows[r]].bus_frequency_hz.transpose();
  return EstimateModes(f, every * dt, kPoles, 0.1, 1.0);
}

double LastDisturbanceEnd(const Scenario& s) {
  const std::vector<double> changes = s.disturbances.BreakpointsIn(0.0, s.horizon_s);
  return changes.empty() ? 0.0 : changes.back();
}

namespace {

// "G1.x.delta", ...: the paper's states in a trajectory CSV.
std::vector<std::string> WadcStateColumns(const Case& c) {
  std::vector<std::string> names;
  for (const Generator& g : c.generators) {
    for (const char* q : {"x.delta", "x.omega", "x.E", "x.Efd"}) names.push_back(g.id + "." + q);
  }
  return names;
}

}  // namespace

Eigen::MatrixXd ReadTrajectoryStates(const std::string& path, const Case& c) {
  return ReadCsvColumns(path, WadcStateColumns(c)).transpose();
}

void WriteTrajectoryCsv(const std::string& path, const Scenario& s, const Trajectory& traj) {
  std::vector<std::string> header{"time_s"};
  for (const std::string& n : traj.model->state_names()) header.push_back(n);
  for (const std::string& n : WadcStateColumns(s.grid)) header.push_back(n);
  for (const Generator& g : s.grid.generators)
    header.push_back("f_bus" + std::to_string(g.bus) + "_hz");
  for (const Generator& g : s.grid.generators) header.push_back("vt_bus" + std::to_string(g.bus));
  for (const Vsc& v : s.grid.vscs) {
    header.push_back(v.id + ".P");
    header.push_back(v.id + ".Q");
  }
  for (const Generator& g : s.grid.generators) header.push_back("u." + g.id + ".dV");
  for (const Vsc& v : s.grid.vscs) header.push_back("u." + v.id + ".dP");
  const int cols = static_cast<int>(header.size());
  Eigen::MatrixXd m(static_cast<int>(traj.steps.size()), cols);
  for (int r = 0; r < m.rows(); ++r) {
    const PlantOutputs& o = traj.steps[r];
    Eigen::VectorXd vsc(2 * o.vsc_power.size());
    for (int v = 0; v < o.vsc_power.size(); ++v)
      vsc.segment<2>(2 * v) << o.vsc_power(v).real(), o.vsc_power(v).imag();
    // u applied from this row's time on (none after the last row).
    const int num_inputs = static_cast<int>(s.grid.generators.size() + s.grid.vscs.size());
    const Eigen::VectorXd u = r < static_cast<int>(traj.inputs.size())
                                  ? traj.inputs[r]
                                  : Eigen::VectorXd::Zero(num_inputs);
    m.row(r) << o.time_s, o.state.transpose(), o.wadc_state.transpose(),
        o.bus_frequency_hz.transpose(), o.terminal_voltage.transpose(), vsc.transpose(),
        u.transpose();
  }
  WriteMatrixCsv(path, m, header);
}

}  // namespace wadc
