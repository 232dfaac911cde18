// The discrete algebraic Riccati equation P = A'PA - A'PB (R + B'PB)^-1 B'PA + Q and the
// optimal (unstructured) LQR gain: the reference every structured design is measured by.
#pragma once

#include <Eigen/Dense>

namespace wadc {

// Solves the DARE by the structured doubling algorithm (quadratic convergence). Throws
// SolverError when it does not converge ((A, B) not stabilizable or (A, Q) not detectable).
Eigen::MatrixXd SolveDare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                          const Eigen::MatrixXd& q, const Eigen::MatrixXd& r);

// K = (R + B'PB)^-1 B'PA, so that u = -K x minimizes sum x'Qx + u'Ru.
Eigen::MatrixXd LqrGain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                        const Eigen::MatrixXd& q, const Eigen::MatrixXd& r);

}  // namespace wadc
