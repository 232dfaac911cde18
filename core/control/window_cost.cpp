#include "core/control/window_cost.hpp"

namespace wadc {

PerturbationStatistics EstimateStatistics(const Eigen::MatrixXd& samples,
                                          const Eigen::VectorXd& q) {
  PerturbationStatistics s;
  const double n = static_cast<double>(samples.cols());
  s.mean = samples.rowwise().mean();
  const Eigen::MatrixXd e = samples.colwise() - s.mean;
  s.w = e * e.transpose() / n;
  const Eigen::RowVectorXd quad = (e.array().square().colwise() * q.array()).colwise().sum();
  s.m3 = e * quad.transpose() / n;
  const double tr_wq = (s.w.diagonal().array() * q.array()).sum();
  s.m4 = (quad.array() - tr_wq).square().mean();
  return s;
}

double RiskOf(const WindowCost& c, const PerturbationStatistics& s, const Eigen::VectorXd& q,
              int steps) {
  if (c.diverged) return kInfiniteCost;
  const Eigen::MatrixXd wq = s.w * q.asDiagonal();
  const double random_steps = static_cast<double>(steps - 1) / steps;
  return c.risk_form + random_steps * (s.m4 - 4.0 * (wq * wq).trace());
}

Lagrangian MaxOracle(const WindowCost& c, double risk, double tolerance_c, double lambda_max) {
  if (c.diverged) return {kInfiniteCost, lambda_max};
  const double lambda = risk > tolerance_c ? lambda_max : 0.0;
  return {c.r0() + lambda * (risk - tolerance_c), lambda};
}

}  // namespace wadc
