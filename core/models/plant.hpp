// The nonlinear test plant: a machine model and the network, integrated by SUNDIALS ARKODE
// (adaptive explicit Runge-Kutta, see plant.cpp for why) on the exactly reduced ODE, one
// control step at a time with the inputs held over the step. Results land on the fixed step
// grid whatever steps the integrator takes.
#pragma once

#include <Eigen/Dense>
#include <memory>

#include "core/control_step.hpp"
#include "core/error.hpp"
#include "core/models/disturbance.hpp"
#include "core/models/grid_ode.hpp"

namespace wadc {

// A generator left the synchronism bound: the step's outputs are valid and show it.
class SynchronismLost : public SolverError {
 public:
  using SolverError::SolverError;
};

// Everything a step produces, for CSV output and for the controllers.
struct PlantOutputs {
  double time_s = 0.0;
  Eigen::VectorXd state;             // the model's own states
  Eigen::VectorXd wadc_state;        // the paper's 4 states per SG (deviations)
  Eigen::VectorXd bus_frequency_hz;  // generator terminal buses, absolute
  Eigen::VectorXd terminal_voltage;  // magnitudes, pu
  Eigen::VectorXcd vsc_power;        // delivered P + jQ, pu
};

struct PlantOptions {
  double step_s = kControlStepS;
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;
  // A generator whose speed leaves 60 Hz by more than this has lost synchronism: the run
  // stops there with an error instead of integrating a collapse.
  double max_speed_deviation_hz = 5.0;
};

// What grid_sim and the simulator step: one control step at a time, u held over it.
class Plant {
 public:
  virtual ~Plant() = default;
  // Advances one step with u = [dV (per SG); dP_v (per VSC)] held; throws SolverError when
  // it cannot (SynchronismLost when a generator left the bound: the step's outputs stand).
  virtual void Step(const Eigen::VectorXd& u) = 0;
  virtual const PlantOutputs& outputs() const = 0;
  virtual int num_inputs() const = 0;
};

class NonlinearPlant final : public Plant {
 public:
  NonlinearPlant(const Case& c, const PowerFlowResult& pf,
                 std::shared_ptr<const MachineModel> model, DisturbanceSchedule disturbances,
                 PlantOptions options = {});
  ~NonlinearPlant();
  NonlinearPlant(const NonlinearPlant&) = delete;
  NonlinearPlant& operator=(const NonlinearPlant&) = delete;

  // Throws SolverError also when the integrator fails (a collapsing network).
  void Step(const Eigen::VectorXd& u) override;
  const PlantOutputs& outputs() const override { return outputs_; }
  double time_s() const { return time_s_; }
  const MachineModel& model() const { return grid_.model(); }
  int num_inputs() const override;

 public:
  struct Integrator;  // SUNDIALS objects and what the callback sees (defined in plant.cpp)

 private:
  GridInputs InputsAt(double t) const;
  void IntegrateTo(double t_end);
  bool SetNetworkFor(double t);  // true when the network changed
  void UpdateOutputs();
  void CheckSynchronism() const;

  const Case& case_;
  const PowerFlowResult& pf_;
  DisturbanceSchedule disturbances_;
  PlantOptions options_;
  GridOde grid_;
  Eigen::VectorXcd vsc_power0_;
  Eigen::VectorXd u_;  // held input of the current step
  Eigen::VectorXd x_;
  double time_s_ = 0.0;
  long step_index_ = 0;
  NetworkChanges network_now_;
  std::unique_ptr<Integrator> integrator_;
  std::vector<bool> kicked_;  // speed kicks already applied
  PlantOutputs outputs_;
};

}  // namespace wadc
