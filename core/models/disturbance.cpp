#include "core/models/disturbance.hpp"

#include <algorithm>

namespace wadc {

namespace {
bool Active(double t, double start, double end) { return t >= start && t < end; }
}  // namespace

void DisturbanceSchedule::InputsAt(double t, Eigen::VectorXd* dv_ref, Eigen::VectorXd* dp_mech,
                                   Eigen::VectorXcd* ds_vsc) const {
  for (const InputPulse& p : pulses) {
    if (!Active(t, p.start_s, p.end_s)) continue;
    switch (p.channel) {
      case InputPulse::Channel::kExciterReference:
        (*dv_ref)(p.unit) += p.value_pu;
        break;
      case InputPulse::Channel::kMechanicalPower:
        (*dp_mech)(p.unit) += p.value_pu;
        break;
      case InputPulse::Channel::kVscActivePower:
        (*ds_vsc)(p.unit) += p.value_pu;
        break;
      case InputPulse::Channel::kVscReactivePower:
        (*ds_vsc)(p.unit) += std::complex<double>(0.0, p.value_pu);
        break;
    }
  }
}

NetworkChanges DisturbanceSchedule::NetworkAt(double t) const {
  NetworkChanges changes;
  for (const NetworkEvent& e : network_events) {
    if (!Active(t, e.start_s, e.end_s)) continue;
    changes.branches_out.insert(changes.branches_out.end(), e.branches_out.begin(),
                                e.branches_out.end());
    changes.bus_shunts.insert(changes.bus_shunts.end(), e.bus_shunts.begin(), e.bus_shunts.end());
  }
  return changes;
}

std::vector<double> DisturbanceSchedule::BreakpointsIn(double t0, double t1) const {
  std::vector<double> times;
  auto add = [&](double t) {
    if (t > t0 && t < t1) times.push_back(t);
  };
  for (const InputPulse& p : pulses) {
    add(p.start_s);
    add(p.end_s);
  }
  for (const SpeedKick& k : kicks) add(k.start_s);
  for (const NetworkEvent& e : network_events) {
    add(e.start_s);
    add(e.end_s);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

}  // namespace wadc
