#include "core/models/plant.hpp"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.hpp"

namespace wadc {

// SUNDIALS ARKODE's explicit Runge-Kutta stepper and what its right-hand side sees.
//
// Why explicit: once the network is reduced out exactly, the grid ODE is not stiff (the
// fastest eigenvalues of the 68-bus plant are about -40/s with the paper's exciters and
// -92/s with the data's, against a 10 ms control step),
// and the inputs jump at every control step. A one-step method restarts at a jump for free;
// a multistep BDF (CVODE) must rebuild its history and refactor its Newton matrix each time,
// which made a closed-loop run ~10x slower here. The adaptive Dormand-Prince 5(4) pair
// keeps the local error within the tolerances and lands exactly on every step and event.
struct NonlinearPlant::Integrator {
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  const GridOde* grid = nullptr;
  GridInputs segment_inputs;  // held over the current integration segment
  ~Integrator() {
    ERKStepFree(&mem);
    N_VDestroy(y);
    SUNContext_Free(&context);
  }
};

namespace {

Eigen::Map<Eigen::VectorXd> View(N_Vector v) {
  return {N_VGetArrayPointer(v), static_cast<Eigen::Index>(N_VGetLength(v))};
}

int Rhs(sunrealtype, N_Vector y, N_Vector ydot, void* user) {
  const auto* in = static_cast<const NonlinearPlant::Integrator*>(user);
  try {
    const Eigen::VectorXd dx = in->grid->Derivatives(View(y), in->segment_inputs);
    if (!dx.allFinite()) return 1;  // recoverable: the stepper retries with a smaller step
    View(ydot) = dx;
    return 0;
  } catch (const SolverError&) {
    return 1;
  }
}

bool SameInputs(const GridInputs& a, const GridInputs& b) {
  return a.machine.dv_ref == b.machine.dv_ref && a.machine.dp_mech == b.machine.dp_mech &&
         a.vsc_power == b.vsc_power;
}

}  // namespace

NonlinearPlant::NonlinearPlant(const Case& c, const PowerFlowResult& pf,
                               std::shared_ptr<const MachineModel> model,
                               DisturbanceSchedule disturbances, PlantOptions options)
    : case_(c),
      pf_(pf),
      disturbances_(std::move(disturbances)),
      options_(options),
      grid_(MakeGridOde(c, pf, model)),
      vsc_power0_(NominalVscPower(c)),
      u_(Eigen::VectorXd::Zero(model->num_generators() + static_cast<int>(c.vscs.size()))),
      network_now_(),
      integrator_(std::make_unique<Integrator>()),
      kicked_(disturbances_.kicks.size(), false) {
  // Start at the operating point without any disturbance: an event at t = 0 (a pulse, a
  // fault, an outage) acts from the first step on, not on the initial state.
  const int ng = model->num_generators();
  const GridInputs undisturbed{{Eigen::VectorXd::Zero(ng), Eigen::VectorXd::Zero(ng)}, vsc_power0_};
  x_ = RefinedEquilibrium(grid_, undisturbed);
  Integrator& in = *integrator_;
  if (SUNContext_Create(nullptr, &in.context) != 0) throw SolverError("SUNContext_Create failed");
  in.y = N_VNew_Serial(static_cast<sunindextype>(x_.size()), in.context);
  View(in.y) = x_;
  in.grid = &grid_;
  in.segment_inputs = undisturbed;
  in.mem = ERKStepCreate(Rhs, 0.0, in.y, in.context);
  if (in.mem == nullptr) throw SolverError("ERKStepCreate failed");
  ERKStepSetTableNum(in.mem, ARKODE_DORMAND_PRINCE_7_4_5);
  ERKStepSStolerances(in.mem, options_.relative_tolerance, options_.absolute_tolerance);
  ERKStepSetMaxNumSteps(in.mem, 100000);
  ERKStepSetUserData(in.mem, &in);
  UpdateOutputs();
}

NonlinearPlant::~NonlinearPlant() = default;

int NonlinearPlant::num_inputs() const { return static_cast<int>(u_.size()); }

GridInputs NonlinearPlant::InputsAt(double t) const {
  const int ng = grid_.model().num_generators();
  const int nv = static_cast<int>(vsc_power0_.size());
  GridInputs in{{u_.head(ng), Eigen::VectorXd::Zero(ng)}, vsc_power0_};
  Eigen::VectorXcd ds_vsc = u_.tail(nv).cast<std::complex<double>>();
  disturbances_.InputsAt(t, &in.machine.dv_ref, &in.machine.dp_mech, &ds_vsc);
  in.vsc_power += ds_vsc;
  return in;
}

bool NonlinearPlant::SetNetworkFor(double t) {
  NetworkChanges wanted = disturbances_.NetworkAt(t);
  if (wanted.branches_out == network_now_.branches_out &&
      wanted.bus_shunts == network_now_.bus_shunts) {
    return false;
  }
  grid_.SetNetwork(ReducedNetwork(case_, pf_, grid_.model().source_impedance(), wanted));
  network_now_ = std::move(wanted);
  return true;
}

void NonlinearPlant::IntegrateTo(double t_end) {
  // Inputs and network are held over [time_s_, t_end): the segment ends where anything
  // jumps, so no Runge-Kutta step straddles a jump. A state jump (a speed kick) or a new
  // right-hand side restarts the stepper from the current state.
  const double mid = 0.5 * (time_s_ + t_end);
  bool restart = false;
  for (std::size_t k = 0; k < disturbances_.kicks.size(); ++k) {
    const SpeedKick& kick = disturbances_.kicks[k];
    if (!kicked_[k] && std::abs(kick.start_s - time_s_) < 1e-9) {
      kicked_[k] = true;
      x_(grid_.model().first_state(kick.generator) + 1) += kick.delta_omega_rad_s;
      restart = true;
    }
  }
  restart |= SetNetworkFor(mid);
  GridInputs inputs = InputsAt(mid);
  restart |= !SameInputs(inputs, integrator_->segment_inputs);
  integrator_->segment_inputs = std::move(inputs);
  void* mem = integrator_->mem;
  if (restart) {
    View(integrator_->y) = x_;
    ERKStepReset(mem, time_s_, integrator_->y);
  }
  ERKStepSetStopTime(mem, t_end);
  sunrealtype t_reached = time_s_;
  const int flag = ERKStepEvolve(mem, t_end, integrator_->y, &t_reached, ARK_NORMAL);
  if (flag < 0) {
    std::ostringstream msg;
    msg << "plant integration failed at t = " << t_reached
        << " s: " << ERKStepGetReturnFlagName(flag)
        << " (the network or a state has diverged; see the disturbances and the gain)";
    throw SolverError(msg.str());
  }
  x_ = View(integrator_->y);
  time_s_ = t_end;
}

void NonlinearPlant::Step(const Eigen::VectorXd& u) {
  if (u.size() != u_.size()) throw SolverError("plant input has the wrong size");
  if (!u.allFinite()) throw SolverError("plant input is not finite");
  u_ = u;
  // Step ends are whole multiples of the step, so event times on the grid stay on it.
  const double t_end = static_cast<double>(++step_index_) * options_.step_s;
  constexpr double kTimeTolerance = 1e-9;
  for (double t_break :
       disturbances_.BreakpointsIn(time_s_ + kTimeTolerance, t_end - kTimeTolerance)) {
    IntegrateTo(t_break);
  }
  IntegrateTo(t_end);
  UpdateOutputs();
  CheckSynchronism();
}

void NonlinearPlant::CheckSynchronism() const {
  const MachineModel& model = grid_.model();
  for (int g = 0; g < model.num_generators(); ++g) {
    const double deviation_hz = x_(model.first_state(g) + 1) / (2.0 * std::numbers::pi);
    if (!(std::abs(deviation_hz) <= options_.max_speed_deviation_hz)) {
      std::ostringstream msg;
      msg << "generator " << case_.generators[g].id << " speed deviates by " << deviation_hz
          << " Hz at t = " << time_s_ << " s (limit " << options_.max_speed_deviation_hz
          << " Hz): the system has lost synchronism";
      throw SynchronismLost(msg.str());
    }
  }
}

// The outputs at time t are the left limits: the network and inputs of the segment that
// ended at t (at an event time the state is continuous, the algebraic quantities are not).
void NonlinearPlant::UpdateOutputs() {
  const MachineModel& model = grid_.model();
  const GridInputs& in = integrator_->segment_inputs;
  const GridSnapshot now = grid_.Solve(x_, in);
  const Eigen::VectorXd dx = model.Derivatives(x_, now.source_current, in.machine);
  // Bus frequency: the rate of the terminal-voltage angle along the trajectory, by a
  // central difference along dx/dt (exact up to O(h^2), no noise from the output grid).
  constexpr double kH = 1e-6;
  const Eigen::VectorXcd v_plus = grid_.Solve(x_ + kH * dx, in).terminal_voltage;
  const Eigen::VectorXcd v_minus = grid_.Solve(x_ - kH * dx, in).terminal_voltage;
  const int ng = model.num_generators();
  outputs_.time_s = time_s_;
  outputs_.state = x_;
  outputs_.wadc_state = model.WadcState(x_);
  outputs_.bus_frequency_hz.resize(ng);
  outputs_.terminal_voltage = now.terminal_voltage.cwiseAbs();
  for (int g = 0; g < ng; ++g) {
    const double rate = std::arg(v_plus(g) / v_minus(g)) / (2.0 * kH);
    outputs_.bus_frequency_hz(g) = case_.frequency_hz + rate / (2.0 * std::numbers::pi);
  }
  outputs_.vsc_power.resize(in.vsc_power.size());
  for (int v = 0; v < in.vsc_power.size(); ++v) {
    outputs_.vsc_power(v) =
        grid_.network().DeliveredPower(v, in.vsc_power(v), std::abs(now.vsc_voltage(v)));
  }
}

}  // namespace wadc
