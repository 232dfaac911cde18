// Closed-loop rollouts of the discrete linear model over the cost window: u = -K x (the
// design model, no delay) or u = -K x~ through the WAMS channel (delays and losses). One
// loop for both, so that the costs of training and of testing are the same computation.
#pragma once

#include <Eigen/Dense>

#include "core/analysis/linear_model.hpp"
#include "core/learning/lqr_cost.hpp"
#include "core/control/wams_channel.hpp"

namespace wadc {

// One realization of the disturbance: the initial state and the noise xi_t (64 x steps,
// or empty for none).
struct Disturbance {
  Eigen::VectorXd x0;
  Eigen::MatrixXd noise;
};

// The risk term 4 x'QWQx + 4 x'QM3 in factored form: W = F F' (W has the rank of the
// input, so F is thin), evaluated per step as 4 |F'Qx|^2 + 4 (Qx)'M3.
struct RiskForm {
  Eigen::MatrixXd f;
  Eigen::VectorXd m3;
};
RiskForm MakeRiskForm(const PerturbationStatistics& s);

struct WindowSpec {
  const Eigen::MatrixXd* a = nullptr;  // the discrete model
  const Eigen::MatrixXd* b = nullptr;
  CostWeights weights;
  const RiskForm* risk = nullptr;      // null: no risk term
  int steps = 2000;                    // T
};

// u = -K x: the closed loop the design sees.
WindowCost Rollout(const WindowSpec& spec, const Eigen::MatrixXd& k, const Disturbance& d);

// u = -K x~ through `channel` (which must be fresh); `perturbation` (if not null) receives
// what the channel adds to the dynamics, B (u(x~) - u(x)) = -B beta_t of eq. (7), one
// column per step (zeros after a divergence).
WindowCost RolloutThroughChannel(const WindowSpec& spec, const Eigen::MatrixXd& k,
                                 const Disturbance& d, WamsChannel& channel,
                                 Eigen::MatrixXd* perturbation = nullptr);

// Rc by its definition (eq. 8) on one rollout of u = -K x with the noise of `d`: the mean
// over the window of (x_{t+1}' Q x_{t+1} - E[x_{t+1}' Q x_{t+1} | x_t])^2, the conditional
// mean taken with the statistics s of the noise (mean, W).
double RiskByDefinition(const WindowSpec& spec, const Eigen::MatrixXd& k, const Disturbance& d,
                        const PerturbationStatistics& s);

}  // namespace wadc
