// A scenario's time simulation on the nonlinear plant, with an optional full-state WADC gain
// u = -K x (x: the paper's 64 states), recorded on the step grid.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "core/analysis/mode_estimate.hpp"
#include "core/models/plant.hpp"
#include "core/simulation/scenario.hpp"

namespace wadc {

struct Trajectory {
  std::shared_ptr<const MachineModel> model;
  std::vector<PlantOutputs> steps;      // t = 0, dt, 2 dt, ...
  std::vector<Eigen::VectorXd> inputs;  // u applied on [t_k, t_k+1)
  std::string failure;                  // empty when the run reached the horizon
  bool lost_synchronism = false;        // the failure: a generator slipped a pole
  // What the scenario's attacks and sample checks did to the WAMS samples, summed over the
  // links each control node's gain row uses (Simulate; each DDS agent reports its own).
  LinkTampering wams;
};

// K with a row per control input (SGs, then VSCs): the scenario's gain, zero rows added.
Eigen::MatrixXd FullGain(const Scenario& s);
PlantOptions PlantOptionsOf(const Scenario& s);
int NumSteps(const Scenario& s);

// The scenario's plant (nonlinear of its order, or linear) at its first step; sets
// traj->model (for the linear plant the 4th-order model, whose states are the paper's).
std::unique_ptr<Plant> MakePlant(const Scenario& s, Trajectory* traj);

// Steps the plant with u held over the step and appends the step to `traj`; false when the
// run must stop (`failure` says why; a step that lost synchronism is kept, it shows it).
bool AdvancePlant(Plant& plant, const Eigen::VectorXd& u, Trajectory* traj);

// Runs the scenario; an integrator failure ends the run early with `failure` set, keeping
// the steps computed so far.
Trajectory Simulate(const Scenario& s);

// What a run did, in the paper's measures, Q = R = I on the paper's states and inputs.
struct TrajectoryMetrics {
  double state_cost = 0.0;  // 1/T sum_t x_t' x_t over the steps run
  double input_cost = 0.0;  // 1/T sum_t u_t' u_t
  double msfd_hz2 = 0.0;    // mean square frequency deviation of the generator buses
  double max_frequency_deviation_hz = 0.0;
  // The system frequency: the centre of inertia sum H_i omega_i / sum H_i of the rotor
  // speeds. MSFD as the paper's Section V-D defines it, 1/T sum_t (f_t - f_ref)^2.
  double msfd_coi_hz2 = 0.0;
  double max_coi_deviation_hz = 0.0;
  double r0() const { return state_cost + input_cost; }
};
TrajectoryMetrics Measure(const Trajectory& traj, const Case& grid);

// f_coi - f_ref (Hz) of one step: the inertia-weighted mean of the SGs' speed deviations.
double CoiFrequencyDeviationHz(const PlantOutputs& step, const Case& grid);

// The inter-area modes (0.1-1 Hz) that the generator-bus frequencies of a run show from
// `from_s` on (after its last disturbance): Prony analysis on 0.05 s samples, the most
// energetic first. Empty when fewer than 5 s remain or the run failed.
std::vector<Mode> InterAreaModesSeen(const Trajectory& traj, double from_s);
// When the scenario's last disturbance event has happened (0 without any).
double LastDisturbanceEnd(const Scenario& s);

// CSV with a header: time, every model state, the paper's states, generator-bus
// frequencies, terminal voltages, VSC P and Q.
void WriteTrajectoryCsv(const std::string& path, const Scenario& s, const Trajectory& traj);
// The paper's states of every step of such a CSV: 4 per SG (the case's order), a column per
// step.
Eigen::MatrixXd ReadTrajectoryStates(const std::string& path, const Case& c);

}  // namespace wadc
