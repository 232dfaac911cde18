// The linear WADC model of the paper: x' = A_c x + B_c u (eq. 2) and its zero-order-hold
// discretization x_{t+1} = A x_t + B u_t (eq. 3). x = [delta, omega, E, E_fd] per SG
// (rad, rad/s, pu, pu deviations), u = [dV (per SG); dP_v (per VSC)] in pu.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "core/models/grid_ode.hpp"
#include "core/models/machine_model.hpp"

namespace wadc {

struct LinearModel {
  Eigen::MatrixXd ac, bc;  // continuous time
  Eigen::MatrixXd a, b;    // discrete time, step dt_s
  double dt_s = 0.0;
  std::vector<std::string> state_names, input_names;
  int num_generators = 0, num_vscs = 0;
};

// A_c, B_c of the 4th-order model by the analytic Jacobians of paper eqs. (4)-(5): the VSC
// bus equations S_v(delta, E, theta, V) = P_v + j Q_v are solved for d(theta, V) and
// substituted into dP_e and dI_d. `grid` must hold a FluxDecayModel.
LinearModel LinearizeFluxDecay(const GridOde& grid, const Eigen::VectorXcd& vsc_power, double dt_s);

// A_c, B_c of any machine model by central differences of the grid ODE (used for the
// 6th-order plant, whose states are not the paper's). Inputs as above.
LinearModel LinearizeNumerically(const GridOde& grid, const Eigen::VectorXcd& vsc_power,
                                 double dt_s, double step = 1e-6);

// Zero-order hold: expm([[A_c, B_c], [0, 0]] dt) = [[A, B], [0, I]].
void Discretize(LinearModel& m, double dt_s);

std::vector<std::string> InputNames(const Case& c);

// W with WadcState(x) = W (x - x_eq): maps a model's states to the paper's 64 (identity for
// the 4th-order model), so that a gain K on the paper's states acts as u = -K W x.
Eigen::MatrixXd WadcStateMap(const MachineModel& model);

// The closed loop under u = -K W x (K may have fewer rows than inputs: the SG-only designs):
// A_c - B_c K W and A - B K W.
struct ClosedLoop {
  Eigen::MatrixXd ac, a;
};
ClosedLoop CloseLoop(const LinearModel& lin, const Eigen::MatrixXd& k, const Eigen::MatrixXd& w);

// Everything a study of one case needs: the case, its power flow, the machine model at that
// operating point and its linearization (analytic for the 4th order, numerical for the 6th).
struct LinearizedCase {
  Case grid;
  PowerFlowResult power_flow;
  std::shared_ptr<const MachineModel> model;
  LinearModel linear;
};
LinearizedCase LinearizeCase(Case c, ModelOrder order, ExciterChoice exciters, double dt_s);

}  // namespace wadc
