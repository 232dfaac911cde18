#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/analysis/riccati.hpp"

namespace wadc {
namespace {

TEST(Riccati, ScalarDareHasItsClosedForm) {
  // p = a^2 p - a^2 b^2 p^2 / (r + b^2 p) + q  <=>  b^2 p^2 + (r - a^2 r - q b^2) p - q r = 0.
  const double a = 1.2, b = 0.5, q = 2.0, r = 3.0;
  const double bb = b * b, lin = r - a * a * r - q * bb;
  const double p = (-lin + std::sqrt(lin * lin + 4.0 * bb * q * r)) / (2.0 * bb);
  const Eigen::MatrixXd pm = SolveDare(Eigen::MatrixXd::Constant(1, 1, a),
                                       Eigen::MatrixXd::Constant(1, 1, b),
                                       Eigen::MatrixXd::Constant(1, 1, q),
                                       Eigen::MatrixXd::Constant(1, 1, r));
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
  EXPECT_LT(Eigen::EigenSolver<Eigen::MatrixXd>(a - b * k).eigenvalues().cwiseAbs().maxCoeff(), 1.0);
}

TEST(Riccati, UnstabilizableSystemIsAnError) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2) * 1.5, b(2, 1);
  b << 1.0, 0.0;  // the second unstable state has no input
  EXPECT_THROW(SolveDare(a, b, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1)),
               SolverError);
}

}  // namespace
}  // namespace wadc
