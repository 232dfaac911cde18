#include <gtest/gtest.h>

#include <cmath>

#include "core/analysis/gain_cost.hpp"
#include "core/analysis/riccati.hpp"
#include "core/error.hpp"

namespace wadc {
namespace {

TEST(Riccati, ScalarDareHasItsClosedForm) {
  // p = a^2 p - a^2 b^2 p^2 / (r + b^2 p) + q  <=>  b^2 p^2 + (r - a^2 r - q b^2) p - q r = 0.
  const double a = 1.2, b = 0.5, q = 2.0, r = 3.0;
  const double bb = b * b, lin = r - a * a * r - q * bb;
  const double p = (-lin + std::sqrt(lin * lin + 4.0 * bb * q * r)) / (2.0 * bb);
  const Eigen::MatrixXd pm =
      SolveDare(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
  EXPECT_NEAR(pm(0, 0), p, 1e-10 * p);
}

TEST(Riccati, SolutionSatisfiesTheEquationAndStabilizes) {
  Eigen::MatrixXd a(3, 3), b(3, 1);
  a << 1.1, 0.2, 0.0, 0.0, 0.9, 0.3, 0.1, 0.0, 1.05;  // unstable
  b << 0.0, 0.0, 1.0;
  const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(3, 3), r = Eigen::MatrixXd::Identity(1, 1);
  const Eigen::MatrixXd p = SolveDare(a, b, q, r);
  const Eigen::MatrixXd residual =
      a.transpose() * p * a -
      a.transpose() * p * b * (r + b.transpose() * p * b).inverse() * b.transpose() * p * a + q - p;
  EXPECT_LE(residual.cwiseAbs().maxCoeff(), 1e-9 * p.norm());
  const Eigen::MatrixXd k = LqrGain(a, b, q, r);
  EXPECT_LT(Eigen::EigenSolver<Eigen::MatrixXd>(a - b * k).eigenvalues().cwiseAbs().maxCoeff(),
            1.0);
}

TEST(Riccati, UnstabilizableSystemIsAnError) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2) * 1.5, b(2, 1);
  b << 1.0, 0.0;  // the second unstable state has no input
  EXPECT_THROW(SolveDare(a, b, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1)),
               SolverError);
}

TEST(GainCost, ScalarLoopHasItsClosedForm) {
  // x+ = (a - b k) x from x0 ~ (0, s0): X = s0 / (1 - (a - b k)^2), cost q X + r k^2 X.
  const double a = 1.05, b = 0.5, k = 0.6, s0 = 2.0, q = 3.0, r = 4.0, dt = 0.01;
  const auto m = [](double v) { return Eigen::MatrixXd::Constant(1, 1, v); };
  const auto v = [](double x) { return Eigen::VectorXd::Constant(1, x); };
  const GainCost c = InfiniteHorizonCost(m(a), m(b), m(k), m(s0), v(q), v(r), dt);
  const double closed = a - b * k, x = s0 / (1.0 - closed * closed);
  ASSERT_TRUE(c.stable);
  EXPECT_NEAR(c.state_cost(0), q * x, 1e-12 * q * x);
  EXPECT_NEAR(c.input_energy(0), r * k * k * x, 1e-12 * r * k * k * x);
  EXPECT_DOUBLE_EQ(c.fixed_cost(), q * s0);
  // The DARE gain's cost is tr(P Sigma0), and no other gain costs less.
  const Eigen::MatrixXd p = SolveDare(m(a), m(b), m(q), m(r));
  const Eigen::MatrixXd k_opt = LqrGain(m(a), m(b), m(q), m(r));
  const GainCost best = InfiniteHorizonCost(m(a), m(b), k_opt, m(s0), v(q), v(r), dt);
  EXPECT_NEAR(best.total(), p(0, 0) * s0, 1e-9 * p(0, 0) * s0);
  EXPECT_LT(best.total(), c.total());
}

TEST(GainCost, UnstableLoopGivesItsGrowthRate) {
  const auto m = [](double v) { return Eigen::MatrixXd::Constant(1, 1, v); };
  const GainCost c = InfiniteHorizonCost(m(1.05), m(0.5), m(0.02), m(1.0), Eigen::VectorXd::Ones(1),
                                         Eigen::VectorXd::Ones(1), 0.01);
  EXPECT_FALSE(c.stable);
  EXPECT_NEAR(c.growth_rate_per_s, std::log(1.05 - 0.5 * 0.02) / 0.01, 1e-9);
  EXPECT_NEAR(c.unstable_participation(0), 1.0, 1e-12);
}

}  // namespace
}  // namespace wadc
