// Small-signal analysis: eigenvalues with frequency and damping ratio, participation
// factors, and which generators swing against which in each mode.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "core/analysis/mode.hpp"
#include "core/models/machine_model.hpp"

namespace wadc {

// The left eigenvector (unit norm) of A for its eigenvalue lambda, by inverse iteration on
// a_t = A^T (on A itself: the right one). A matrix inverse of the right eigenvectors would be
// ill-conditioned: with D = 0 the angle reference makes a double zero eigenvalue with a
// single eigenvector.
Eigen::VectorXcd LeftEigenvector(const Eigen::MatrixXcd& a_t, std::complex<double> lambda);

// Every eigenvalue of the continuous-time matrix a_c with imag >= 0, by frequency.
std::vector<Mode> AnalyzeModes(const Eigen::MatrixXd& a_c, const MachineModel& layout);

// Discrete-time matrix a_d at step dt_s: modes of its equivalent continuous eigenvalues
// log(z) / dt_s.
std::vector<Mode> AnalyzeDiscreteModes(const Eigen::MatrixXd& a_d, double dt_s,
                                       const MachineModel& layout);

// Modes with freq in [f_lo, f_hi] Hz (the paper's Table III uses 0.1-2 Hz).
std::vector<Mode> ModesInBand(const std::vector<Mode>& modes, double f_lo_hz, double f_hi_hz);

}  // namespace wadc
