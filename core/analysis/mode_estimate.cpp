#include "core/analysis/mode_estimate.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wadc {

std::vector<Mode> EstimateModes(const Eigen::MatrixXd& signals, double dt_s, int order,
                                double min_hz, double max_hz) {
  const Eigen::Index n = signals.rows(), m = signals.cols(), p = order;
  if (p < 2 || n < 3 * p) {
    throw std::invalid_argument("EstimateModes: " + std::to_string(n) + " samples for " +
                                std::to_string(p) + " poles (needs at least " +
                                std::to_string(3 * p) + ")");
  }
  const Eigen::MatrixXd& y = signals;
  // y_j[k] = sum_i a_i y_j[k - i] + b_j for every signal j and k >= p: one least-squares
  // system, with an intercept per signal for the value it settles at (a pole at z = 1).
  Eigen::MatrixXd lhs = Eigen::MatrixXd::Zero((n - p) * m, p + m);
  Eigen::VectorXd rhs((n - p) * m);
  for (Eigen::Index j = 0; j < m; ++j) {
    for (Eigen::Index k = p; k < n; ++k) {
      const Eigen::Index row = j * (n - p) + (k - p);
      rhs(row) = y(k, j);
      for (Eigen::Index i = 1; i <= p; ++i) lhs(row, i - 1) = y(k - i, j);
      lhs(row, p + j) = 1.0;
    }
  }
  // Minimum-norm: more poles than the signals hold leave the system rank deficient.
  const Eigen::VectorXd a = lhs.completeOrthogonalDecomposition().solve(rhs).head(p);
  // Roots of z^p - a_1 z^(p-1) - ... - a_p: the companion matrix's eigenvalues.
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(p, p);
  companion.row(0) = a.transpose();
  companion.bottomLeftCorner(p - 1, p - 1).setIdentity();
  const Eigen::VectorXcd z = companion.eigenvalues();
  // Each signal as its settled value plus sum_i c_ij z_i^k: the amplitudes by least
  // squares on the Vandermonde matrix.
  Eigen::MatrixXcd vandermonde(n, p + 1);
  for (Eigen::Index i = 0; i < p; ++i) {
    std::complex<double> zk = 1.0;
    for (Eigen::Index k = 0; k < n; ++k, zk *= z(i)) vandermonde(k, i) = zk;
  }
  vandermonde.col(p).setOnes();
  const Eigen::MatrixXcd c =
      vandermonde.completeOrthogonalDecomposition().solve(y.cast<std::complex<double>>());
  std::vector<Mode> modes;
  for (Eigen::Index i = 0; i < p; ++i) {
    if (z(i).imag() <= 0.0 || std::abs(z(i)) == 0.0) continue;
    Mode mode = ModeOf(std::log(z(i)) / dt_s);
    // What the mode puts into the signals over the window: sum_k |c z^k|^2.
    const double r2 = std::norm(z(i));
    const double window = std::abs(r2 - 1.0) < 1e-12
                              ? static_cast<double>(n)
                              : (1.0 - std::pow(r2, static_cast<double>(n))) / (1.0 - r2);
    mode.energy = c.row(i).squaredNorm() * window;
    const bool oscillation = mode.damping < kMaxOscillationDamping;
    if (oscillation && mode.freq_hz >= min_hz && mode.freq_hz <= max_hz) modes.push_back(mode);
  }
  std::sort(modes.begin(), modes.end(),
            [](const Mode& x, const Mode& y) { return x.energy > y.energy; });
  return modes;
}

}  // namespace wadc
