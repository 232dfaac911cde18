#include "core/analysis/small_signal.hpp"

#include <algorithm>

namespace wadc {

using Complex = std::complex<double>;

namespace {

constexpr double kParticipationShare = 0.1;  // of the largest, to count as taking part

}  // namespace

Eigen::VectorXcd LeftEigenvector(const Eigen::MatrixXcd& a_t, Complex lambda) {
  const int n = static_cast<int>(a_t.rows());
  const Complex shift = lambda + Complex(1e-10, 1e-10) * std::max(1.0, std::abs(lambda));
  const Eigen::MatrixXcd m = a_t - shift * Eigen::MatrixXcd::Identity(n, n);
  const auto lu = m.partialPivLu();
  Eigen::VectorXcd w = Eigen::VectorXcd::Ones(n);
  for (int it = 0; it < 3; ++it) w = lu.solve(w).normalized();
  return w;
}

namespace {

// lambda: the continuous eigenvalues to report; `a_t` and its eigenvalues `mu` (equal to
// lambda for a continuous matrix, exp(lambda dt) for a discrete one) give the left vectors.
std::vector<Mode> ModesFrom(const Eigen::VectorXcd& lambda, const Eigen::MatrixXcd& right,
                            const Eigen::MatrixXcd& a_t, const Eigen::VectorXcd& mu,
                            const MachineModel& layout) {
  const int ng = layout.num_generators();
  std::vector<Mode> modes;
  for (int k = 0; k < lambda.size(); ++k) {
    if (lambda(k).imag() < 0.0) continue;
    const Eigen::VectorXcd w = LeftEigenvector(a_t, mu(k));
    const Complex scale = w.transpose() * right.col(k);
    Mode m = ModeOf(lambda(k));
    m.generator_participation = Eigen::VectorXd::Zero(ng);
    for (int s = 0; s < right.rows(); ++s) {
      m.generator_participation(layout.generator_of_state(s)) +=
          std::abs(right(s, k) * w(s) / scale);
    }
    const double total = m.generator_participation.sum();
    if (total > 0.0) m.generator_participation /= total;
    const double largest = m.generator_participation.maxCoeff();
    int reference = 0;
    m.generator_participation.maxCoeff(&reference);
    const Complex speed_ref = right(layout.first_state(reference) + 1, k);
    for (int g = 0; g < ng; ++g) {
      if (m.generator_participation(g) < kParticipationShare * largest) continue;
      const Complex speed = right(layout.first_state(g) + 1, k);
      (std::real(speed * std::conj(speed_ref)) >= 0.0 ? m.group_a : m.group_b).push_back(g);
    }
    modes.push_back(std::move(m));
  }
  std::sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) {
    return a.freq_hz != b.freq_hz ? a.freq_hz < b.freq_hz
                                  : a.eigenvalue.real() < b.eigenvalue.real();
  });
  return modes;
}

}  // namespace

std::vector<Mode> AnalyzeModes(const Eigen::MatrixXd& a_c, const MachineModel& layout) {
  Eigen::EigenSolver<Eigen::MatrixXd> eig(a_c);
  return ModesFrom(eig.eigenvalues(), eig.eigenvectors(), a_c.transpose().cast<Complex>(),
                   eig.eigenvalues(), layout);
}

std::vector<Mode> AnalyzeDiscreteModes(const Eigen::MatrixXd& a_d, double dt_s,
                                       const MachineModel& layout) {
  Eigen::EigenSolver<Eigen::MatrixXd> eig(a_d);
  // A_d and its continuous equivalent log(A_d) / dt share their eigenvectors.
  const Eigen::VectorXcd z = eig.eigenvalues();
  const Eigen::VectorXcd lambda = z.array().log() / dt_s;
  return ModesFrom(lambda, eig.eigenvectors(), a_d.transpose().cast<Complex>(), z, layout);
}

std::vector<Mode> ModesInBand(const std::vector<Mode>& modes, double f_lo_hz, double f_hi_hz) {
  std::vector<Mode> band;
  std::copy_if(modes.begin(), modes.end(), std::back_inserter(band),
               [&](const Mode& m) { return m.freq_hz >= f_lo_hz && m.freq_hz <= f_hi_hz; });
  return band;
}

}  // namespace wadc
