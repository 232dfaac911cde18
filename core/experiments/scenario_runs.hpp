// One design on one test scenario: the 6th-order run and the paper's measures of it.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>

#include "core/control/delay_compensator.hpp"
#include "core/simulation/scenario.hpp"
#include "core/simulation/simulation.hpp"

namespace wadc {

// A design under test: its gain (no rows: no WADC) and, for DC-15/DC-30, the delay
// compensator that wraps it.
struct DesignUnderTest {
  std::string name;       // "VSC-Risk", "DC-15", "no-WADC"
  std::string gain_file;  // empty: no WADC
  Eigen::MatrixXd gain;
  std::optional<DelayCompensatorSpec> compensator;
};

struct RunMeasures {
  bool completed = false;
  bool lost_synchronism = false;
  double reached_s = 0.0;
  double state_cost = 0.0;  // 1/T sum x'x, the paper's states
  double input_cost = 0.0;  // 1/T sum u' R u, R = r I
  double objective() const { return state_cost + input_cost; }
  double msfd_coi_hz2 = 0.0;
  double msfd_bus_hz2 = 0.0;  // at the bus of `watched_generator`
  double peak_coi_hz = 0.0;
  double peak_bus_hz = 0.0;
  // Of the watched bus, after the impulse's own samples (core/experiments/swing_measures).
  double swing_peak_bus_hz = 0.0;
  double settling_bus_s = 0.0;  // within 2 % of the run's swing peak from here on; inf: never
  double seen_freq_hz = 0.0;    // the most energetic inter-area mode the run shows; NaN: none
  double seen_damping = 0.0;
  double wall_s = 0.0;
};

// Runs `scenario` with the design (its gain and compensator replace the scenario's), r the
// input weight of the cost, watched_generator the SG whose bus frequency is reported
// (the paper's bus 3: G3). With `trajectory`, keeps the run.
RunMeasures RunDesign(Scenario scenario, const DesignUnderTest& design, double r,
                      int watched_generator, Trajectory* trajectory = nullptr);

// f - f_ref (Hz) of the bus of SG g at every step of a run.
Eigen::VectorXd BusFrequencyDeviationHz(const Trajectory& traj, int g, double nominal_hz);

}  // namespace wadc
