#include "core/analysis/mode_estimate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/analysis/linear_model.hpp"
#include "core/analysis/small_signal.hpp"
#include "tests/test_paths.hpp"

namespace wadc {
namespace {

constexpr double kPi = std::numbers::pi;

// Signals that are exact sums of two damped sinusoids with known frequency and damping.
Eigen::MatrixXd TwoModeRingDown(double dt, int samples) {
  const double f[2] = {0.4, 0.8}, zeta[2] = {0.1, 0.05};
  Eigen::MatrixXd y(samples, 3);
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < samples; ++k) {
      const double t = k * dt;
      y(k, j) = 0.0;
      for (int i = 0; i < 2; ++i) {
        const double wn = 2 * kPi * f[i] / std::sqrt(1 - zeta[i] * zeta[i]);
        y(k, j) += (1.0 + j + 2 * i) * std::exp(-zeta[i] * wn * t) *
                   std::cos(2 * kPi * f[i] * t + 0.7 * j + i);
      }
    }
  }
  return y;
}

TEST(ModeEstimate, RecoversKnownModesExactly) {
  // Two oscillatory modes are four poles; mean removal adds none worth the name.
  const auto modes = EstimateModes(TwoModeRingDown(0.05, 400), 0.05, 4, 0.1, 2.0);
  ASSERT_EQ(modes.size(), 2u);
  const Mode& slow = modes[0].freq_hz < modes[1].freq_hz ? modes[0] : modes[1];
  const Mode& fast = modes[0].freq_hz < modes[1].freq_hz ? modes[1] : modes[0];
  EXPECT_NEAR(slow.freq_hz, 0.4, 1e-9);
  EXPECT_NEAR(slow.damping, 0.1, 1e-9);
  EXPECT_NEAR(fast.freq_hz, 0.8, 1e-9);
  EXPECT_NEAR(fast.damping, 0.05, 1e-9);
}

TEST(ModeEstimate, SparePolesDoNotHideTheModes) {
  // More poles than the signals hold: the two true modes still carry the energy.
  const auto modes = EstimateModes(TwoModeRingDown(0.05, 400), 0.05, 16, 0.1, 2.0);
  ASSERT_GE(modes.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const double f = modes[i].freq_hz < 0.6 ? 0.4 : 0.8, zeta = f < 0.6 ? 0.1 : 0.05;
    EXPECT_NEAR(modes[i].freq_hz, f, 1e-6) << i;
    EXPECT_NEAR(modes[i].damping, zeta, 1e-6) << i;
  }
}

TEST(ModeEstimate, RingDownOfTheLinearModelShowsItsEigenvalues) {
  // The free response of the open-loop 68-bus linear model (unstable: its least damped
  // modes grow): the modes carrying most of the speeds' response must be eigenvalues of A,
  // found by eigenanalysis independently.
  const LinearizedCase lc =
      LinearizeCase(LoadCase(test::Ieee68()), ModelOrder::kFourth, ExciterChoice::kPaper, 0.01);
  const int ng = static_cast<int>(lc.grid.generators.size());
  Eigen::VectorXd x = lc.linear.b.leftCols(ng) * Eigen::VectorXd::LinSpaced(ng, 1.0, -1.0);
  Eigen::MatrixXd speeds(300, ng);  // 15 s every 0.05 s
  for (int k = 0; k < speeds.rows(); ++k) {
    for (int g = 0; g < ng; ++g) speeds(k, g) = x(kWadcStatesPerGenerator * g + 1);
    for (int step = 0; step < 5; ++step) x = lc.linear.a * x;
  }
  const auto seen = EstimateModes(speeds, 0.05, 24, 0.1, 2.0);
  ASSERT_GE(seen.size(), 2u);
  const auto modes = ModesInBand(AnalyzeDiscreteModes(lc.linear.a, 0.01, *lc.model), 0.1, 2.0);
  for (int i = 0; i < 2; ++i) {  // the two that carry the most of the response
    double nearest = 1e9;
    for (const Mode& m : modes)
      nearest = std::min(nearest, std::abs(m.eigenvalue - seen[i].eigenvalue));
    EXPECT_LT(nearest, 1e-2 * std::abs(seen[i].eigenvalue))
        << seen[i].freq_hz << " Hz, damping " << seen[i].damping;
  }
}

}  // namespace
}  // namespace wadc
