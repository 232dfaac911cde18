// The synchronous generators as an ODE in their own states, given the currents the network
// draws from their internal sources. Models differ in the source behind which the network
// sees them (E behind x'_d for the 4th-order model, E'' behind x''_d for the 6th-order one).
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "core/io/case.hpp"
#include "core/io/power_flow_result.hpp"
#include "core/models/exciter.hpp"

namespace wadc {

// Exogenous machine inputs, as deviations from the operating point.
struct MachineInputs {
  Eigen::VectorXd dv_ref;   // exciter reference offsets (the WADC input dV), pu
  Eigen::VectorXd dp_mech;  // mechanical power offsets (disturbances), pu
};

// Per generator the measured state of the paper is x_i = [delta, omega, E, E_fd]:
// rotor angle (rad), speed deviation (rad/s, electrical, so that d(delta)/dt = omega),
// q-axis transient voltage and field voltage (pu), all as deviations from the equilibrium.
inline constexpr int kWadcStatesPerGenerator = 4;

class MachineModel {
 public:
  virtual ~MachineModel() = default;

  int num_generators() const { return static_cast<int>(generators_.size()); }
  int num_states() const { return static_cast<int>(equilibrium_.size()); }
  // Absolute states at the power-flow operating point.
  const Eigen::VectorXd& equilibrium() const { return equilibrium_; }
  // r_a + j x of the source behind which the network sees each generator.
  const Eigen::VectorXcd& source_impedance() const { return source_impedance_; }
  const Eigen::VectorXd& mechanical_power() const { return p_mech_; }
  const Eigen::VectorXd& voltage_reference() const { return v_ref_; }
  const std::vector<std::string>& state_names() const { return state_names_; }
  // Index of generator g's first state; every model starts a generator with delta, omega.
  int first_state(int g) const { return first_state_[g]; }
  int generator_of_state(int k) const;
  double omega0() const { return omega0_; }

  // The internal source voltages in the network frame.
  virtual Eigen::VectorXcd Emf(const Eigen::VectorXd& x) const = 0;
  // dx/dt given the source currents (network frame) the network returns for Emf(x).
  virtual Eigen::VectorXd Derivatives(const Eigen::VectorXd& x, const Eigen::VectorXcd& current,
                                      const MachineInputs& inputs) const = 0;
  // The paper's 4 states per generator, as deviations from the equilibrium.
  virtual Eigen::VectorXd WadcState(const Eigen::VectorXd& x) const = 0;

 protected:
  MachineModel(const Case& c, std::vector<Generator> generators);
  // Terminal phasors of every generator from the power flow.
  void TerminalPhasors(const Case& c, const PowerFlowResult& pf, Eigen::VectorXcd* v,
                       Eigen::VectorXcd* i) const;
  double SwingAcceleration(int g, double omega, double p_elec, const MachineInputs& in) const;

  std::vector<Generator> generators_;
  double omega0_;
  Eigen::VectorXd equilibrium_;
  Eigen::VectorXcd source_impedance_;
  Eigen::VectorXd p_mech_, v_ref_;
  std::vector<std::string> state_names_;
  std::vector<int> first_state_;
};

// Rotation from the network frame to generator dq axes (q axis at angle delta).
std::complex<double> ToDq(std::complex<double> network_phasor, double delta);
std::complex<double> FromDq(std::complex<double> dq_phasor, double delta);

// Paper eq. (1) with the standard flux-decay form of (1c):
//   d(delta)/dt = omega,  2H/omega0 d(omega)/dt = P_m - P_e - D omega/omega0,
//   T'_d0 dE/dt = E_fd - E - (x_d - x'_d) I_d,   I_d = Q_e / E,
//   T_a dE_fd/dt = -E_fd + K_a (V_ref + dV - (E - x'_d I_d)).
// E at angle delta behind x'_d, no transient saliency. States [delta, omega, E, E_fd].
class FluxDecayModel final : public MachineModel {
 public:
  FluxDecayModel(const Case& c, const PowerFlowResult& pf);
  Eigen::VectorXcd Emf(const Eigen::VectorXd& x) const override;
  Eigen::VectorXd Derivatives(const Eigen::VectorXd& x, const Eigen::VectorXcd& current,
                              const MachineInputs& inputs) const override;
  Eigen::VectorXd WadcState(const Eigen::VectorXd& x) const override;
  const Generator& generator(int g) const { return generators_[g]; }

 private:
  std::vector<std::unique_ptr<Exciter>> exciters_;
};

enum class ExciterChoice {
  kPaper,  // the first-order exciter of eq. (1d) on every generator
  kData,   // the source data's DC1/static exciters; constant field where it has none
};

// Sixth-order (subtransient) generators, Sauer & Pai's model with the stator algebraic:
// states [delta, omega, E'_q, E'_d, psi_1d, psi_2q] plus the exciter's states. The network
// sees E'' behind r_a + j x''_d, which needs x''_q = x''_d (no subtransient saliency).
// The paper's exciter regulates what eq. (1d) regulates in the 4th-order model, the q-axis
// terminal voltage (E - x'_d I_d there, V_q here), so that the WADC input acts through the
// same law in both; the data's DC1/static exciters regulate |V_t| as real AVRs do.
class SubtransientModel final : public MachineModel {
 public:
  SubtransientModel(const Case& c, const PowerFlowResult& pf, ExciterChoice exciters);
  Eigen::VectorXcd Emf(const Eigen::VectorXd& x) const override;
  Eigen::VectorXd Derivatives(const Eigen::VectorXd& x, const Eigen::VectorXcd& current,
                              const MachineInputs& inputs) const override;
  Eigen::VectorXd WadcState(const Eigen::VectorXd& x) const override;

 private:
  struct Fluxes {
    double psi_d2, psi_q2;  // subtransient flux linkages psi''_d, psi''_q
  };
  Fluxes SubtransientFluxes(int g, const double* xg) const;
  double RegulatedVoltage(std::complex<double> v_terminal, double delta) const;
  std::vector<std::unique_ptr<Exciter>> exciters_;
  bool regulate_q_axis_;
};

enum class ModelOrder { kFourth, kSixth };

std::shared_ptr<const MachineModel> MakeMachineModel(const Case& c, const PowerFlowResult& pf,
                                                     ModelOrder order, ExciterChoice exciters);

}  // namespace wadc
