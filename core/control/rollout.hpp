// Closed-loop rollouts of the discrete linear model over the cost window: u = -K x (the
// design model, no delay) or u = -K x~ through the WAMS channel (delays and losses). One
// loop for both, so that the costs of training and of testing are the same computation.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "core/analysis/linear_model.hpp"
#include "core/control/rollout_kernel.hpp"
#include "core/control/wams_channel.hpp"
#include "core/control/window_cost.hpp"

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
// The form of W = B_K cov_y B_K' (M3 = 0), the perturbation of eq. 7 with E[y y'] = cov_y:
// F = B_K cov_y^(1/2), from the inputs' small covariance rather than W's.
RiskForm InputRiskForm(const Eigen::MatrixXd& b_k, const Eigen::MatrixXd& cov_y);

struct WindowSpec {
  const Eigen::MatrixXd* a = nullptr;  // the discrete model
  const Eigen::MatrixXd* b = nullptr;
  CostWeights weights;
  const RiskForm* risk = nullptr;  // null: no risk term
  int steps = 2000;                // T
};

// u = -K x: the closed loop the design sees.
WindowCost Rollout(const WindowSpec& spec, const Eigen::MatrixXd& k, const Disturbance& d);

// One closed loop of a batch: u = -K x from the disturbance d, with its risk form (null: none).
struct LoopSample {
  const Eigen::MatrixXd* k = nullptr;
  const RiskForm* risk = nullptr;
  const Disturbance* d = nullptr;
};

// The costs of many closed loops on spec's model (spec.risk unused: each sample has its own),
// each Rollout's to round-off, by the kernel of core/control/rollout_kernel.hpp (x_{t+1} =
// A_K x_t in the CPU's widest vectors, u_t and the risk's F'Q x_t a matrix product over
// steps), on `threads` threads (0: all cores). A sample's costs are the same bits whatever the
// other samples, its place among them, the threads and the instruction set. The gains must
// have the same number of rows.
std::vector<WindowCost> RolloutBatch(const WindowSpec& spec, const std::vector<LoopSample>& samples,
                                     int threads,
                                     rollout_kernel::Isa isa = rollout_kernel::BestIsa());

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
