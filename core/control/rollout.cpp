#include "core/control/rollout.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace wadc {
namespace {

// F with F F' = s for a symmetric positive semidefinite s, thin: the eigenvectors of the
// eigenvalues above round-off, scaled by their square roots.
Eigen::MatrixXd ThinFactor(const Eigen::MatrixXd& s) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(s);
  const double floor = 1e-12 * std::max(eig.eigenvalues().maxCoeff(), 1e-300);
  std::vector<int> keep;
  for (int k = 0; k < eig.eigenvalues().size(); ++k) {
    if (eig.eigenvalues()(k) > floor) keep.push_back(k);
  }
  return eig.eigenvectors()(Eigen::all, keep) * eig.eigenvalues()(keep).cwiseSqrt().asDiagonal();
}

}  // namespace

RiskForm MakeRiskForm(const PerturbationStatistics& s) { return {ThinFactor(s.w), s.m3}; }

RiskForm InputRiskForm(const Eigen::MatrixXd& b_k, const Eigen::MatrixXd& cov_y) {
  return {b_k * ThinFactor(cov_y), Eigen::VectorXd::Zero(b_k.rows())};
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
      cost_.risk_form +=
          4.0 * (spec_.risk->f.transpose() * qx_).squaredNorm() + 4.0 * qx_.dot(spec_.risk->m3);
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

namespace {

namespace rk = rollout_kernel;

// A copy of m in the top left corner of a rows x cols Buffer of zeros (column-major).
rk::Buffer Padded(const Eigen::MatrixXd& m, int rows, int cols) {
  rk::Buffer out(static_cast<std::size_t>(rows) * cols);
  Eigen::Map<Eigen::MatrixXd>(out.data(), rows, cols).topLeftCorner(m.rows(), m.cols()) = m;
  return out;
}

// What the kernel reads of the model: Q and R, padded.
struct PaddedModel {
  PaddedModel(const WindowSpec& spec, int inputs)
      : n8(rk::Padded(static_cast<int>(spec.a->rows()))),
        m8(rk::Padded(inputs)),
        q(Padded(spec.weights.q, n8, 1)),
        r(Padded(spec.weights.r.head(inputs), m8, 1)),
        model{q.data(),   r.data(),        static_cast<int>(spec.a->rows()), n8, m8,
              spec.steps, kDivergenceBound} {}
  int n8, m8;
  rk::Buffer q, r;
  rk::Model model;
};

// What it reads of a sample: A - B K, [-K; F'Q], Q M3 (where M3 is not zero) and x0.
struct PaddedLoop {
  PaddedLoop(const WindowSpec& spec, const LoopSample& s, const rk::Model& m)
      : r(s.risk != nullptr ? static_cast<int>(s.risk->f.cols()) : 0),
        linear(s.risk != nullptr && (s.risk->m3.array() != 0.0).any()),
        a_k(Padded(*spec.a - spec.b->leftCols(s.k->rows()) * *s.k, m.n8, m.n8)),
        g(Padded(InputAndRiskRows(*s.k, s.risk, spec.weights.q, m.m8), m.m8 + rk::Padded(r), m.n8)),
        qm3(Padded(
            linear ? Eigen::VectorXd(spec.weights.q.cwiseProduct(s.risk->m3)) : Eigen::VectorXd(),
            m.n8, 1)),
        x0(Padded(s.d->x0, m.n8, 1)),
        loop{a_k.data(),
             g.data(),
             rk::Padded(r),
             linear ? qm3.data() : nullptr,
             x0.data(),
             s.d->noise.data(),
             static_cast<int>(s.d->noise.cols())} {}
  // [-K; F'Q], the rows of F'Q from row m8 on.
  static Eigen::MatrixXd InputAndRiskRows(const Eigen::MatrixXd& k, const RiskForm* risk,
                                          const Eigen::VectorXd& q, int m8) {
    const Eigen::Index r = risk != nullptr ? risk->f.cols() : 0;
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(m8 + r, k.cols());
    g.topRows(k.rows()) = -k;
    if (r > 0) g.bottomRows(r) = risk->f.transpose() * q.asDiagonal();
    return g;
  }
  int r;
  bool linear;
  rk::Buffer a_k, g, qm3, x0;
  rk::Loop loop;
};

WindowCost CostOf(const rk::Sums& s, int steps) {
  if (s.diverged) return {kInfiniteCost, kInfiniteCost, kInfiniteCost, true};
  const double t = static_cast<double>(steps);
  return {s.state / t, s.input / t, s.risk / t, false};
}

}  // namespace

std::vector<WindowCost> RolloutBatch(const WindowSpec& spec, const std::vector<LoopSample>& samples,
                                     int threads, rollout_kernel::Isa isa) {
  if (samples.empty()) return {};
  const int inputs = static_cast<int>(samples.front().k->rows());
  for (const LoopSample& s : samples) {
    if (s.k->rows() != inputs || s.k->cols() != spec.a->rows()) {
      throw InputError("RolloutBatch: every gain must be " + std::to_string(inputs) + " x " +
                       std::to_string(spec.a->rows()));
    }
  }
  const PaddedModel model(spec, inputs);
  std::vector<WindowCost> out(samples.size());
  ParallelFor(static_cast<int>(samples.size()), threads, [&](int i) {
    const PaddedLoop loop(spec, samples[i], model.model);
    out[i] = CostOf(rk::RollLoop(isa, model.model, loop.loop), spec.steps);
  });
  return out;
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
