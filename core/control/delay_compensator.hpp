// The delay-compensated WADC of the paper's Section V baselines DC-15 and DC-30 (after
// Beiraghi et al.): a control node reads the time tag of each PMU packet, estimates its
// link's delay (with a relative error up to 15 % or 30 %), and predicts the present state
// from the delayed one with the design model before applying its row of K:
//
//   x^_t = A^D x-(t - D) + sum_{j = t-D}^{t-1} A^{t-1-j} B u_j,
//
// where D is the largest estimated delay among the links the node's gain row uses and
// x-(t - D) holds, per SG, the sample the node believes was taken at step t - D (its own
// SG's state it measures at once). The inputs u_j of every node are taken as known: the
// compensator is given the applied input history, the most it could know (a central
// predictor with the commands exchanged), which makes it the strongest DC baseline.
// With exact estimates and no losses the prediction on the linear plant is exact from
// step D + 1 on (the disturbance at step 0 is not known to it), so the compensated loop
// then applies the undelayed loop's -K x_t.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "core/control/wams_channel.hpp"

namespace wadc {

// The scenario's `delay_compensator` section.
struct DelayCompensatorSpec {
  double max_relative_error = 0.0;  // |h^_i / h_i - 1| <= this, uniform per link
  std::uint64_t seed = 0;           // of the estimation errors
};

// h^_i = h_i (1 + e_i) with e_i ~ U[-max_relative_error, max_relative_error] per SG link,
// from one std::mt19937_64(seed) in SG order, rounded to whole steps.
std::vector<int> EstimatedDelaySteps(const ChannelModel& channel, const DelayCompensatorSpec& spec);

class DelayCompensator {
 public:
  // a, b: the discrete design model (64 states, one column per control input); k: the gain
  // (a row per control node of the channel it will read); estimated_delay_steps: h^_i per
  // SG. The prediction uses every SG's state, not only those of the node's gain row: a
  // model-based predictor needs the whole state (the DC literature assumes it measured).
  DelayCompensator(Eigen::MatrixXd a, Eigen::MatrixXd b, Eigen::MatrixXd k,
                   std::vector<int> estimated_delay_steps);

  // u_t after the channel has delivered step t's samples (WamsChannel::Publish).
  Eigen::VectorXd Control(const WamsChannel& channel);
  // The inputs applied on [t, t + 1): call once per step after Control.
  void Applied(const Eigen::VectorXd& u) { inputs_.push_back(u); }
  // x^ of control node l at the last Control.
  const Eigen::VectorXd& Prediction(int node) const { return predictions_[node]; }
  // D of control node l.
  int Horizon(int node) const { return horizon_[node]; }

 private:
  struct Sample {
    long believed_step;
    Eigen::Vector4d state;
  };
  void Start(const WamsChannel& channel);
  void Store(int node, const NodeChannel& channel);
  Eigen::VectorXd Reconstruct(int node, long tau);
  // sum_{j = t-d}^{t-1} A^{t-1-j} B u_j: the inputs' part of a d-step prediction.
  Eigen::VectorXd InputResponse(long t, int d) const;

  Eigen::MatrixXd a_, b_, k_;
  std::vector<int> estimated_delay_;
  std::vector<Eigen::MatrixXd> a_power_;                // A^d, d = 0 .. the largest D
  std::vector<int> horizon_;                            // D per node
  std::vector<std::vector<std::vector<Sample>>> seen_;  // per node and SG, oldest first
  std::vector<std::vector<long>> held_step_;            // per node and SG, the last stored
  std::vector<Eigen::VectorXd> inputs_;                 // u_0, u_1, ...
  std::vector<Eigen::VectorXd> predictions_;
};

}  // namespace wadc
