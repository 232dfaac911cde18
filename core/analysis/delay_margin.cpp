#include "core/analysis/delay_margin.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "core/error.hpp"

namespace wadc {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kInitialAngles = 4096;
constexpr int kAnglesPerDelayStep = 32;    // g winds about h times faster in z^{-h}
constexpr double kMaxPhaseJump = kPi / 4;  // neighbours closer than this in phase: resolved
constexpr double kMinAngleSpacing = 1e-10;
constexpr double kMaxHalfTurnError = 0.05;
// An eigenvalue within rounding of the unit circle is not asymptotically stable: the open
// loop's common rotor angle sits at z = 1 in exact arithmetic, and at 1 - 1e-15 in floating
// point.
constexpr double kOnCircleTolerance = 1e-9;

// Phase differences wrapped to [-pi, pi).
double Wrapped(double d) { return d - 2 * kPi * std::floor((d + kPi) / (2 * kPi)); }

// arg g(e^{i theta}), from the LU factors' diagonal and the permutation's sign (the
// determinant's magnitude over- or underflows for large n; its phase does not).
double PhaseOfG(const DelaySystem& s, int h, double theta) {
  const std::complex<double> z = std::polar(1.0, theta);
  const Eigen::Index n = s.a1.rows();
  Eigen::MatrixXcd m = -s.a1.cast<std::complex<double>>() -
                       std::polar(1.0, -h * theta) * s.a2.cast<std::complex<double>>();
  m.diagonal().array() += z;
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(m);
  std::complex<double> unit = lu.permutationP().determinant() < 0 ? -1.0 : 1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::complex<double> d = lu.matrixLU()(i, i);
    unit *= d / std::abs(d);
  }
  return std::arg(unit);
}

// The angles whose phase step to the next one exceeds kMaxPhaseJump.
std::vector<std::size_t> PhaseJumps(const std::vector<double>& phase) {
  std::vector<std::size_t> left;
  for (std::size_t i = 0; i + 1 < phase.size(); ++i) {
    if (std::abs(Wrapped(phase[i + 1] - phase[i])) > kMaxPhaseJump) left.push_back(i);
  }
  return left;
}

}  // namespace

DelaySystem DelayedFeedback(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                            const Eigen::MatrixXd& k, const Eigen::MatrixXd& remote_mask) {
  if (remote_mask.rows() != k.rows() || remote_mask.cols() != k.cols() || k.cols() != a.rows() ||
      k.rows() > b.cols()) {
    throw InputError("DelayedFeedback: K, its mask, A and B do not fit together");
  }
  const Eigen::MatrixXd b_k = b.leftCols(k.rows());
  const Eigen::MatrixXd k_remote = k.cwiseProduct(remote_mask);
  return {a - b_k * (k - k_remote), -b_k * k_remote};
}

int WindingNumber(const DelaySystem& s, int h) {
  const int count = kInitialAngles + kAnglesPerDelayStep * h;
  std::vector<double> theta(count), phase(count);
  for (int i = 0; i < count; ++i) {
    theta[i] = kPi * i / (count - 1);
    phase[i] = PhaseOfG(s, h, theta[i]);
  }
  for (std::vector<std::size_t> left = PhaseJumps(phase); !left.empty(); left = PhaseJumps(phase)) {
    std::vector<double> finer_theta, finer_phase;
    finer_theta.reserve(theta.size() + left.size());
    finer_phase.reserve(theta.size() + left.size());
    std::size_t next = 0;
    for (std::size_t i = 0; i < theta.size(); ++i) {
      finer_theta.push_back(theta[i]);
      finer_phase.push_back(phase[i]);
      if (next < left.size() && left[next] == i) {
        ++next;
        if (theta[i + 1] - theta[i] < kMinAngleSpacing) {
          throw SolverError(fmt::format("h = {}: a characteristic root on the unit circle", h));
        }
        const double mid = 0.5 * (theta[i] + theta[i + 1]);
        finer_theta.push_back(mid);
        finer_phase.push_back(PhaseOfG(s, h, mid));
      }
    }
    theta.swap(finer_theta);
    phase.swap(finer_phase);
  }
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < phase.size(); ++i) total += Wrapped(phase[i + 1] - phase[i]);
  const double half_turns = total / kPi;
  const long winding = std::lround(half_turns);
  if (std::abs(half_turns - static_cast<double>(winding)) > kMaxHalfTurnError) {
    throw SolverError(fmt::format("h = {}: winding number {} is not an integer", h, half_turns));
  }
  return static_cast<int>(winding);
}

int UnstableRootCount(const DelaySystem& s, int h) {
  if (h == 0) {
    const Eigen::VectorXcd roots =
        Eigen::EigenSolver<Eigen::MatrixXd>(s.a1 + s.a2, false).eigenvalues();
    return static_cast<int>((roots.array().abs() >= 1.0 - kOnCircleTolerance).count());
  }
  return static_cast<int>(s.a1.rows()) - WindingNumber(s, h);
}

DelayMargin BisectMargin(const std::function<bool(int)>& stable, int max_steps) {
  if (!stable(0)) return {DelayMargin::Status::kUnstable, std::nullopt};
  if (stable(max_steps)) return {DelayMargin::Status::kBeyond, max_steps};
  int lo = 0, hi = max_steps;
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    (stable(mid) ? lo : hi) = mid;
  }
  return {DelayMargin::Status::kOk, lo};
}

std::string StatusName(DelayMargin::Status status) {
  switch (status) {
    case DelayMargin::Status::kOk:
      return "ok";
    case DelayMargin::Status::kBeyond:
      return "beyond";
    case DelayMargin::Status::kUnstable:
      return "unstable";
  }
  return "";
}

std::string DescribeMargin(const DelayMargin& m, int max_steps, double step_s) {
  switch (m.status) {
    case DelayMargin::Status::kUnstable:
      return "unstable at 0";
    case DelayMargin::Status::kBeyond:
      return fmt::format("> {:.2f} s", max_steps * step_s);
    case DelayMargin::Status::kOk:
      return fmt::format("{:.2f} s", *m.h_max_steps * step_s);
  }
  return "";
}

LinearDelayMargin LinearMargin(const DelaySystem& s, int max_steps,
                               const std::function<void(const LinearProbe&)>& progress) {
  ProbeRecords<LinearProbe> probes(
      [&s](int h) {
        return LinearProbe{h, UnstableRootCount(s, h)};
      },
      progress);
  const DelayMargin margin = BisectMargin([&](int h) { return probes.At(h).stable(); }, max_steps);
  return {margin, probes.ByDelay()};
}

}  // namespace wadc
