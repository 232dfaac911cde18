#include "core/analysis/linear_plant.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.hpp"

namespace wadc {

LinearPlant::LinearPlant(const Case& c, LinearModel lin, DisturbanceSchedule disturbances,
                         PlantOptions options)
    : case_(c),
      lin_(std::move(lin)),
      disturbances_(std::move(disturbances)),
      options_(options),
      kicked_(disturbances_.kicks.size(), false) {
  if (!disturbances_.network_events.empty()) {
    throw InputError(
        "the linear plant has no network: faults, outages and load steps need the 4th- or "
        "6th-order plant");
  }
  for (const InputPulse& p : disturbances_.pulses) {
    if (p.channel == InputPulse::Channel::kMechanicalPower ||
        p.channel == InputPulse::Channel::kVscReactivePower) {
      throw InputError(
          "the linear plant's inputs are the exciter references and the VSC active "
          "powers: mechanical power and VSC reactive power pulses need the 4th- or 6th-order "
          "plant");
    }
  }
  const int ng = lin_.num_generators;
  outputs_.state = Eigen::VectorXd::Zero(lin_.a.rows());
  outputs_.wadc_state = outputs_.state;
  outputs_.bus_frequency_hz = Eigen::VectorXd::Constant(ng, c.frequency_hz);
  outputs_.terminal_voltage = Eigen::VectorXd::Constant(ng, std::nan(""));
  outputs_.vsc_power = Eigen::VectorXcd::Constant(lin_.num_vscs, std::nan(""));
  ApplyKicks();
}

void LinearPlant::ApplyKicks() {
  for (std::size_t k = 0; k < disturbances_.kicks.size(); ++k) {
    const SpeedKick& kick = disturbances_.kicks[k];
    if (!kicked_[k] && std::abs(kick.start_s - outputs_.time_s) < 1e-9) {
      kicked_[k] = true;
      outputs_.state(kWadcStatesPerGenerator * kick.generator + 1) += kick.delta_omega_rad_s;
    }
  }
}

void LinearPlant::Step(const Eigen::VectorXd& u) {
  const int ng = lin_.num_generators;
  Eigen::VectorXd dv_ref = Eigen::VectorXd::Zero(ng), dp_mech = Eigen::VectorXd::Zero(ng);
  Eigen::VectorXcd ds_vsc = Eigen::VectorXcd::Zero(lin_.num_vscs);
  disturbances_.InputsAt(outputs_.time_s + 0.5 * options_.step_s, &dv_ref, &dp_mech, &ds_vsc);
  Eigen::VectorXd u_total = Eigen::VectorXd::Zero(lin_.b.cols());
  u_total.head(u.size()) = u;
  u_total.head(ng) += dv_ref;
  u_total.tail(lin_.num_vscs) += ds_vsc.real();
  Eigen::VectorXd& x = outputs_.state;
  x = lin_.a * x + lin_.b * u_total;
  ++step_index_;
  outputs_.time_s = static_cast<double>(step_index_) * options_.step_s;
  ApplyKicks();
  outputs_.wadc_state = x;
  for (int g = 0; g < ng; ++g) {
    const double deviation_hz = x(kWadcStatesPerGenerator * g + 1) / (2.0 * std::numbers::pi);
    outputs_.bus_frequency_hz(g) = case_.frequency_hz + deviation_hz;
    if (!(std::abs(deviation_hz) <= options_.max_speed_deviation_hz)) {
      std::ostringstream msg;
      msg << "generator " << case_.generators[g].id << " speed deviates by " << deviation_hz
          << " Hz at t = " << outputs_.time_s << " s (limit " << options_.max_speed_deviation_hz
          << " Hz): the linear model has left the range it stands for";
      throw SynchronismLost(msg.str());
    }
  }
}

}  // namespace wadc
