// Disturbances of a simulation: input impulses and pulses, load steps, faults, line
// outages, VSC power changes. A schedule answers two questions: what the exogenous inputs
// are on an interval, and how the network looks on it.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "core/io/case.hpp"
#include "core/models/network.hpp"

namespace wadc {

// An additive offset on one input channel of one unit over [start_s, end_s).
struct InputPulse {
  enum class Channel {
    kExciterReference,
    kMechanicalPower,
    kVscActivePower,
    kVscReactivePower
  } channel;
  int unit = 0;  // generator or VSC index
  double value_pu = 0.0;
  double start_s = 0.0;
  double end_s = 0.0;  // +inf for a step
};

// An instantaneous kick of a generator's speed at start_s (rad/s).
struct SpeedKick {
  int generator = 0;
  double delta_omega_rad_s = 0.0;
  double start_s = 0.0;
};

// A network change over [start_s, end_s): a bus shunt (fault, load step) or branches out.
struct NetworkEvent {
  double start_s = 0.0;
  double end_s = 0.0;  // +inf for permanent
  std::vector<int> branches_out;
  std::vector<std::pair<int, std::complex<double>>> bus_shunts;
};

struct DisturbanceSchedule {
  std::vector<InputPulse> pulses;
  std::vector<SpeedKick> kicks;
  std::vector<NetworkEvent> network_events;

  // Offsets at time t (pulses active on [start, end)); ds_vsc = dP + j dQ of each VSC.
  void InputsAt(double t, Eigen::VectorXd* dv_ref, Eigen::VectorXd* dp_mech,
                Eigen::VectorXcd* ds_vsc) const;
  NetworkChanges NetworkAt(double t) const;
  // Times in (t0, t1) where anything changes, sorted.
  std::vector<double> BreakpointsIn(double t0, double t1) const;
};

}  // namespace wadc
