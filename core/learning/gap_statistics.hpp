// The delay-induced perturbation of eq. 7 as a function of the gain. Control node l holds the
// states x~(l)_t; the gap Delta(l)_t = x~(l)_t - x_t (zero on its own SG) makes
//   xi'_t = B (u(x~) - u(x)) = -B y_t,   y_{l,t} = K_l Delta(l)_t,
// so W, M3 and m4 of xi' change with every K, while the gaps depend only on the channel and
// the trajectory. The pool holds gaps of rollouts through sampled channels under a reference
// gain; a design evaluates any K on it (refreshing the reference in an outer loop is the
// caller's business: the gaps do depend on the trajectory).
//
// On the linear model a gap is linear in the start x0 = a B_V w, w ~ N(0, I): one rollout per
// SG impulse gives a sample D (states x 16) with Delta = D w, and every moment over w is then
// exact; only the channel draws and the window's steps are sampled. Odd moments vanish (w is
// symmetric): E[xi'] = 0 and M3 = 0 exactly.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "core/control/wams_channel.hpp"
#include "core/control/window_cost.hpp"
#include "core/control_step.hpp"

namespace wadc {

struct GapPool {
  int num_states = 0;
  int num_nodes = 0;  // rows of the gains it serves
  // One gap for every node (no losses: every node holds the same delayed states; a node's
  // own SG is masked by `own_mask`), or each node's own gaps stacked (losses differ per link).
  bool per_node = false;
  double amplitude = 1.0;    // a: the gaps' columns are factors of w ~ N(0, a^2 I)
  Eigen::MatrixXd own_mask;  // nodes x states: 0 where a node reads its own SG
  // E[D D'] over every step of every draw, exact (no thinning): W needs nothing else, and a
  // quadratic function of a thinned estimate of it would be biased by its variance.
  Eigen::MatrixXd covariance;
  // The fourth moment's samples, thinned by importance: sample s is the block of columns
  // [s f, (s + 1) f) of `gaps` (f factors, one per SG impulse), weighted by the inverse of its
  // probability of being kept (Horvitz-Thompson: the weights estimate the uniform measure
  // over the draws' steps; their sum is 1 only in expectation, 0.42 to 0.49 for the shipped
  // gains: the small late gaps, rarely kept, hold the mass but no m4, so the weighted
  // samples estimate m4 and are no measure to draw xi' from).
  Eigen::MatrixXd gaps;
  int factors = 0;
  std::vector<double> weight;
  // Jackknife groups of channel draws (draw mod groups): each group's share of `covariance`
  // and the group of each sample, for the standard error of what the pool estimates.
  std::vector<int> group;
  std::vector<int> step;                          // per sample, its step of the window
  std::vector<Eigen::MatrixXd> group_covariance;  // sum over the group's steps of D D'
  std::vector<long> group_steps;
  long raw_samples = 0;  // (draw, step) pairs before thinning

  int samples() const { return static_cast<int>(weight.size()); }
  int groups() const { return static_cast<int>(group_steps.size()); }
  auto sample(int s) const {
    return gaps.middleCols(static_cast<Eigen::Index>(s) * factors, factors);
  }
};

struct GapPoolOptions {
  double max_delay_s = 0.1;  // h_i ~ U[0, max] per SG
  double loss = 0.0;
  int channel_draws = 16;
  int steps = 2000;  // the window
  double step_s = kControlStepS;
  double amplitude = 1.0;  // a of the impulse x0 = a B_V w
  int kept_per_draw = 64;  // importance thinning: expected fourth-moment samples of a draw
  int threads = 0;
};

// Rollouts of u = -K x~ through `channel_draws` sampled channels under `k_ref`, from the 16
// SG impulses at once. The fourth moment's samples are thinned by importance: a step is kept
// with probability min(1, |D|^4 / tau) and weighted by its inverse (unbiased; the large early
// gaps that carry the fourth moment are all kept). Throws SolverError when a rollout diverges.
GapPool BuildGapPool(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                     const Eigen::MatrixXd& k_ref, const std::vector<ControlNode>& nodes,
                     int num_generators, const GapPoolOptions& options, std::uint64_t seed);

// The statistics of xi' under gain k, with what their gradients need.
struct GainPerturbation {
  Eigen::MatrixXd cov_y;         // E[y y'] (inputs x inputs); W = B cov_y B'
  PerturbationStatistics stats;  // mean 0, W, M3 = 0, m4
};

// `b_k` are the columns of B the gain drives; `q` the diagonal of Q. The fourth moment's
// samples on `threads` threads (0: all cores; the same bits on any number).
GainPerturbation PerturbationAt(const GapPool& pool, const Eigen::MatrixXd& k,
                                const Eigen::MatrixXd& b_k, const Eigen::VectorXd& q,
                                int threads = 1);

// The gradient with respect to K (full matrix; the caller masks the pattern) of
//   f = tr(Gamma cov_y) + beta m4,
// given Gamma = df/d cov_y (symmetric) and beta = df/dm4.
Eigen::MatrixXd PerturbationGradient(const GapPool& pool, const Eigen::MatrixXd& k,
                                     const GainPerturbation& p, const Eigen::MatrixXd& gamma,
                                     double beta, const Eigen::MatrixXd& b_k,
                                     const Eigen::VectorXd& q, int threads = 1);

// Where the risk of gain k comes from: the share of E[(e'Qe)^2] (m4's raw moment) that the
// window's first `early_steps` steps carry, and the share of tr(WQ) that the gaps of each of
// a generator's four states (delta, omega, E, Efd) would make alone.
struct RiskOrigin {
  double m4_share_early = 0.0;
  Eigen::Vector4d w_share_by_state = Eigen::Vector4d::Zero();
};
RiskOrigin OriginOfRisk(const GapPool& pool, const Eigen::MatrixXd& k, const Eigen::MatrixXd& b_k,
                        const Eigen::VectorXd& q, int early_steps);

// The pool without jackknife group `g`.
GapPool WithoutGroup(const GapPool& pool, int g);

// A fixed subsample of a pool's fourth-moment samples, by weight (ZOPG's common random numbers
// within an iteration: every perturbed gain of the iteration sees the same samples).
GapPool Subsample(const GapPool& pool, int samples, std::uint64_t seed);

}  // namespace wadc
