// What one mode of a state matrix is made of and what moves it: each state's participation
// and each input's modal controllability |w' b_j| (right eigenvector ||v|| = 1, left
// eigenvector w' v = 1: the ratio of two inputs on one mode does not depend on the scaling).
#pragma once

#include <Eigen/Dense>
#include <complex>

namespace wadc {

struct ModeShape {
  Eigen::VectorXcd right;               // ||v|| = 1
  Eigen::VectorXcd left;                // w' v = 1
  Eigen::VectorXd state_participation;  // |v_i w_i|, total 1
};

// The mode of `a` at its eigenvalue mu (of a continuous matrix its lambda, of a discrete one
// z = exp(lambda dt)).
ModeShape ShapeOfMode(const Eigen::MatrixXd& a, std::complex<double> mu);

// |w' b_j| for each column b_j of b.
Eigen::VectorXd ModalControllability(const ModeShape& mode, const Eigen::MatrixXd& b);

}  // namespace wadc
