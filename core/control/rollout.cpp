#include "core/control/rollout.hpp"

#include <cmath>

#include "core/error.hpp"

namespace wadc {

RiskForm MakeRiskForm(const PerturbationStatistics& s) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(s.w);
  const double floor = 1e-12 * std::max(eig.eigenvalues().maxCoeff(), 1e-300);
  std::vector<int> keep;
  for (int k = 0; k < eig.eigenvalues().size(); ++k) {
    if (eig.eigenvalues()(k) > floor) keep.push_back(k);
  }
  RiskForm r;
  r.f = eig.eigenvectors()(Eigen::all, keep) *
        eig.eigenvalues()(keep).cwiseSqrt().asDiagonal();
  r.m3 = s.m3;
  return r;
}

namespace {

// Accumulates the window's costs step by step and watches for divergence.
class CostAccumulator {
 public:
  explicit CostAccumulator(const WindowSpec& spec) : spec_(spec) {}

  // Adds step t's x_t and u_t; false once the state has diverged.
  bool Add(const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
    if (!(x.cwiseAbs().maxCoeff() <= kDivergenceBound)) {
      cost_.diverged = true;
      return false;
    }
    const Eigen::VectorXd& q = spec_.weights.q;
    cost_.state_cost += (x.array().square() * q.array()).sum();
    cost_.input_cost += (u.array().square() * spec_.weights.r.head(u.size()).array()).sum();
    if (spec_.risk != nullptr && added_++ > 0) {  // from x_1 on: x_0 is given
      qx_ = q.cwiseProduct(x);
      cost_.risk_form += 4.0 * (spec_.risk->f.transpose() * qx_).squaredNorm() +
                         4.0 * qx_.dot(spec_.risk->m3);
    }
    return true;
  }

  WindowCost Finish() const {
    if (cost_.diverged) return {kInfiniteCost, kInfiniteCost, kInfiniteCost, true};
    const double t = static_cast<double>(spec_.steps);
    return {cost_.state_cost / t, cost_.input_cost / t, cost_.risk_form / t, false};
  }

 private:
  const WindowSpec& spec_;
  WindowCost cost_;
  Eigen::VectorXd qx_;
  int added_ = 0;
};

// x_{t+1} = A x_t + B u_t + xi_t over the window with u_t = control(x_t, t).
template <typename Control>
WindowCost Run(const WindowSpec& spec, const Disturbance& d, Control&& control) {
  CostAccumulator acc(spec);
  Eigen::VectorXd x = d.x0;
  for (int t = 0; t < spec.steps; ++t) {
    const Eigen::VectorXd u = control(x, t);
    if (!acc.Add(x, u)) break;
    x = (*spec.a) * x + spec.b->leftCols(u.size()) * u;
    if (d.noise.cols() > t) x += d.noise.col(t);
  }
  return acc.Finish();
}

}  // namespace

WindowCost Rollout(const WindowSpec& spec, const Eigen::MatrixXd& k, const Disturbance& d) {
  // The hot loop of training: x_{t+1} = (A - B K) x_t, with preallocated vectors.
  const Eigen::MatrixXd a_k = *spec.a - spec.b->leftCols(k.rows()) * k;
  CostAccumulator acc(spec);
  Eigen::VectorXd x = d.x0, next(x.size()), u(k.rows());
  for (int t = 0; t < spec.steps; ++t) {
    u.noalias() = -k * x;
    if (!acc.Add(x, u)) break;
    next.noalias() = a_k * x;
    if (d.noise.cols() > t) next += d.noise.col(t);
    x.swap(next);
  }
  return acc.Finish();
}

WindowCost RolloutThroughChannel(const WindowSpec& spec, const Eigen::MatrixXd& k,
                                 const Disturbance& d, WamsChannel& channel,
                                 Eigen::MatrixXd* perturbation) {
  if (perturbation != nullptr) perturbation->setZero(spec.a->rows(), spec.steps);
  return Run(spec, d, [&](const Eigen::VectorXd& x, int t) -> Eigen::VectorXd {
    channel.Publish(x);
    const Eigen::VectorXd u = StructuredControl(k, channel);
    if (perturbation != nullptr) {
      // beta = u(x~) - u(x): what the delays and losses add to the input (eq. 7).
      perturbation->col(t) = spec.b->leftCols(u.size()) * (u + k * x);
    }
    return u;
  });
}

double RiskByDefinition(const WindowSpec& spec, const Eigen::MatrixXd& k, const Disturbance& d,
                        const PerturbationStatistics& s) {
  const Eigen::VectorXd& q = spec.weights.q;
  const Eigen::MatrixXd a_k = *spec.a - spec.b->leftCols(k.rows()) * k;
  const double tr_wq = (s.w.diagonal().array() * q.array()).sum();
  if (d.noise.cols() < spec.steps) {
    throw SolverError("RiskByDefinition needs a noise column for every step of the window");
  }
  Eigen::VectorXd x = d.x0;
  double sum = 0.0;
  for (int t = 0; t + 1 < spec.steps; ++t) {  // the costs of x_1 ... x_{T-1}, given the past
    const Eigen::VectorXd m = a_k * x + s.mean;
    const Eigen::VectorXd next = a_k * x + d.noise.col(t);
    const double deviation = next.cwiseProduct(q).dot(next) - (m.cwiseProduct(q).dot(m) + tr_wq);
    sum += deviation * deviation;
    x = next;
  }
  return sum / spec.steps;
}

}  // namespace wadc
