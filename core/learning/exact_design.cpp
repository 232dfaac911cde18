#include "core/learning/exact_design.hpp"

#include "core/analysis/lyapunov.hpp"
#include "core/error.hpp"

namespace wadc {
namespace {

DesignCost Unstable() {
  DesignCost c;
  c.r0 = c.state_cost = c.input_cost = c.rc = c.m4 = kInfiniteCost;
  c.stable = false;
  return c;
}

// What the risk needs beyond S: the perturbation at K and its stationary covariance.
struct RiskParts {
  GainPerturbation perturbation;
  Eigen::MatrixXd x;    // X = A_K X A_K' + W
  Eigen::MatrixXd qwq;  // Q W Q
  Eigen::MatrixXd h;    // B'QB
  double tr_wq2 = 0.0;  // tr((WQ)^2)
};

RiskParts RiskAt(const DesignProblem& p, const Eigen::MatrixXd& k, const Eigen::MatrixXd& a_k,
                 const Eigen::MatrixXd& b_k) {
  RiskParts r;
  r.h = b_k.transpose() * p.q.asDiagonal() * b_k;
  if (p.statistics != nullptr) {
    r.perturbation.stats = *p.statistics;
    const Eigen::MatrixXd wq = p.statistics->w * p.q.asDiagonal();
    r.tr_wq2 = (wq * wq).trace();
  } else {
    r.perturbation = PerturbationAt(*p.gaps, k, b_k, p.q, p.threads);
    const Eigen::MatrixXd ch = r.perturbation.cov_y * r.h;  // tr((WQ)^2), W = B cov_y B'
    r.tr_wq2 = (ch * ch).trace();
  }
  const Eigen::MatrixXd& w = r.perturbation.stats.w;
  r.x = DiscreteLyapunov(a_k.transpose(), w);
  r.qwq = p.q.asDiagonal() * w * p.q.asDiagonal();
  return r;
}

}  // namespace

Estimate RiskWithError(const DesignProblem& p, const GapPool& pool, const Eigen::MatrixXd& k) {
  DesignProblem q = p;
  q.gaps = &pool;
  Estimate e{ExactDesignCost(q, k, 0.0, false, true).rc, 0.0};
  std::vector<double> leave_one_out(pool.groups());
  for (int g = 0; g < pool.groups(); ++g) {
    const GapPool without = WithoutGroup(pool, g);
    q.gaps = &without;
    leave_one_out[g] = ExactDesignCost(q, k, 0.0, false, true).rc;
  }
  const Estimate j = MeanOf(leave_one_out);
  e.standard_error =
      j.standard_error * (pool.groups() - 1.0);  // jackknife: sqrt((n-1)/n sum (.)^2)
  return e;
}

double StationaryRisk(const Eigen::MatrixXd& a_k, const PerturbationStatistics& s,
                      const Eigen::VectorXd& q) {
  const Eigen::MatrixXd x = DiscreteLyapunov(a_k.transpose(), s.w);
  const Eigen::MatrixXd wq = s.w * q.asDiagonal();
  return 4.0 * (q.asDiagonal() * s.w * q.asDiagonal() * x).trace() + s.m4 - 4.0 * (wq * wq).trace();
}

DesignCost ExactDesignCost(const DesignProblem& p, const Eigen::MatrixXd& k, double lambda,
                           bool gradient, bool window) {
  const Eigen::MatrixXd b_k = p.b->leftCols(k.rows());
  const Eigen::MatrixXd a_k = *p.a - b_k * k;
  const double t = static_cast<double>(p.steps);
  DesignCost c;
  Eigen::MatrixXd s;
  try {
    s = window ? WindowGramian(a_k.transpose(), p.sigma0, p.steps)
               : DiscreteLyapunov(a_k.transpose(), p.sigma0);
  } catch (const SolverError&) {
    return Unstable();
  }
  const Eigen::MatrixXd qd = p.q.asDiagonal(), rd = p.r.head(k.rows()).asDiagonal();
  c.state_cost = (qd * s).trace() / t;
  c.input_cost = (rd * k * s * k.transpose()).trace() / t;
  c.r0 = c.state_cost + c.input_cost;
  RiskParts risk;
  if (p.has_risk()) {
    try {
      risk = RiskAt(p, k, a_k, b_k);
    } catch (const SolverError&) {
      return Unstable();
    }
    c.m4 = risk.perturbation.stats.m4;
    const double stationary = 4.0 * (risk.qwq * risk.x).trace() + c.m4 - 4.0 * risk.tr_wq2;
    c.rc = (4.0 * (risk.qwq * (s - p.sigma0)).trace() + (t - 1.0) * stationary) / t;
  }
  if (!gradient) return c;
  // d(T R0)/dK = 2 [(R + B'PB) K - B'P A] S, P = A_K'PA_K + Q + K'RK (the LQR policy gradient).
  Eigen::MatrixXd p_k;
  try {
    p_k = DiscreteLyapunov(a_k, qd + k.transpose() * rd * k);
  } catch (const SolverError&) {
    return Unstable();
  }
  c.gradient =
      2.0 * ((rd + b_k.transpose() * p_k * b_k) * k - b_k.transpose() * p_k * *p.a) * s / t;
  if (!p.has_risk() || lambda == 0.0) return c;
  // T Rc through A_K: -2 B' P_M A_K (S + (T - 1) X), P_M = A_K'P_M A_K + 4QWQ; through
  // W = B cov_y B' and m4 (unless frozen): the pool's gradient with Gamma = dRc/dcov_y,
  // beta = dRc/dm4.
  const Eigen::MatrixXd p_m = DiscreteLyapunov(a_k, 4.0 * risk.qwq);
  Eigen::MatrixXd rc_grad = -2.0 * b_k.transpose() * p_m * a_k * (s + (t - 1.0) * risk.x);
  if (p.statistics != nullptr) {
    c.gradient += lambda * rc_grad / t;
    return c;
  }
  const Eigen::MatrixXd d_w =
      4.0 * qd * (s - p.sigma0) * qd + (t - 1.0) * (4.0 * qd * risk.x * qd + p_m);
  const Eigen::MatrixXd& cov = risk.perturbation.cov_y;
  const Eigen::MatrixXd gamma =
      b_k.transpose() * d_w * b_k - (t - 1.0) * 8.0 * risk.h * cov * risk.h;
  rc_grad +=
      PerturbationGradient(*p.gaps, k, risk.perturbation, gamma, t - 1.0, b_k, p.q, p.threads);
  c.gradient += lambda * rc_grad / t;
  return c;
}

}  // namespace wadc
