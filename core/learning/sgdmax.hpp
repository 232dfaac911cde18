// SGDmax with zero-order policy gradients (paper Algorithm 1): on the sparsity pattern of
// the WAMS, U_s uniform on its unit sphere, lambda' from the max-oracle at K + r U_s, the
// estimate (n_K / r) L(K + r U_s, lambda') U_s averaged over M samples, K <- K - eta G.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "core/control/window_cost.hpp"

namespace wadc {

// What the algorithm needs to know of a gain: its window cost for the disturbances of one
// iteration (common random numbers: every sample of the iteration sees the same ones).
struct Evaluation {
  WindowCost cost;
  double risk = 0.0;  // Rc(K)
  Lagrangian lagrangian;
};

class Objective {
 public:
  virtual ~Objective() = default;
  // Draws the disturbances of iteration `iteration` from `seed` (deterministic).
  virtual void BeginIteration(std::uint64_t seed, long iteration) = 0;
  // Evaluates one gain; must be safe to call from several threads at once.
  virtual Evaluation Evaluate(const Eigen::MatrixXd& k) const = 0;
  // Evaluates the M gains of one iteration's estimate, in their order: on `threads` threads
  // here, or spread over rollout workers by a distributed objective.
  virtual std::vector<Evaluation> EvaluateAll(const std::vector<Eigen::MatrixXd>& gains,
                                              int threads) const;
  // The exact expectation of the evaluation over the disturbance distribution (not only the
  // drawn ones): what the training curve shows, free of the sampling noise.
  virtual Evaluation EvaluateExpected(const Eigen::MatrixXd& k) const = 0;
  // Whether k may become the iterate: a finite cost (and, for the exact gradient, a stable
  // closed loop, where the Lyapunov equations have their solution).
  virtual bool Admissible(const Eigen::MatrixXd& k) const = 0;
  // The exact gradient of the objective at k with lambda fixed, where the model allows one.
  virtual Eigen::MatrixXd ExactGradient(const Eigen::MatrixXd& k, double lambda) const = 0;
};

struct SgdmaxOptions {
  double radius = 0.1;      // r
  int samples = 100;        // M
  double step = 1e-4;       // eta
  long iterations = 15000;  // J
  // The paper's one-point estimate uses L(K + r U); `baseline` subtracts L(K), which keeps
  // the estimate unbiased (E[U] = 0) and cuts its variance by orders of magnitude.
  bool baseline = true;
  // `exact`: the Lyapunov-based gradient of the infinite-horizon cost instead of ZOPG
  // (beyond the paper; stable closed loops only).
  bool exact_gradient = false;
  int threads = 0;  // 0: all cores
  std::uint64_t seed = 1;
};

struct IterationRecord {
  long iteration = 0;
  Evaluation at_k;      // L, R0, Rc, lambda at the iterate K^j (drawn disturbances)
  Evaluation expected;  // the same, exactly expected over the disturbance distribution
  double gradient_norm = 0.0;
  int diverged_samples = 0;    // samples with an infinite cost, left out of the average
  bool step_rejected = false;  // K^j - eta G had an infinite cost: K^j kept
  double seconds = 0.0;
};

// U uniform on the unit sphere of the pattern's free entries.
Eigen::MatrixXd SampleDirection(const Eigen::MatrixXd& pattern, std::uint64_t seed);

// The ZOPG estimate at K for the current iteration's disturbances; fills diverged_samples.
Eigen::MatrixXd ZeroOrderGradient(const Objective& objective, const Eigen::MatrixXd& k,
                                  const Eigen::MatrixXd& pattern, const Evaluation& at_k,
                                  const SgdmaxOptions& options, std::uint64_t iteration_seed,
                                  int* diverged_samples);

// One iteration j from K^j: returns the record and updates k (pattern kept bit for bit).
IterationRecord SgdmaxIteration(Objective& objective, Eigen::MatrixXd& k,
                                const Eigen::MatrixXd& pattern, const SgdmaxOptions& options,
                                long iteration);

// Seed of iteration j, from the run's seed: a resumed run redraws exactly the same numbers.
std::uint64_t IterationSeed(std::uint64_t seed, long iteration);

}  // namespace wadc
