// The linear delay margin (argument principle) against the dense eigenvalues of the
// delay-lifted system, and against the closed form of a delayed integrator.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/analysis/delay_margin.hpp"
#include "core/control/structured_gain.hpp"
#include "core/experiments/plant_delay_margin.hpp"
#include "core/io/case.hpp"

namespace wadc {
namespace {

// Eigenvalues on or outside the unit circle of the companion form of
// x_{t+1} = A1 x_t + A2 x_{t-h}: the state [x_t; x_{t-1}; ...; x_{t-h}].
int LiftedUnstableRoots(const DelaySystem& s, int h) {
  const Eigen::Index n = s.a1.rows();
  Eigen::MatrixXd lifted = Eigen::MatrixXd::Zero(n * (h + 1), n * (h + 1));
  lifted.topLeftCorner(n, n) += s.a1;
  lifted.topRightCorner(n, n) += s.a2;
  lifted.bottomLeftCorner(n * h, n * h).setIdentity();
  const Eigen::VectorXcd roots = Eigen::EigenSolver<Eigen::MatrixXd>(lifted, false).eigenvalues();
  return static_cast<int>((roots.array().abs() >= 1.0).count());
}

TEST(DelayMargin, DelayedIntegratorHasItsClosedFormMargin) {
  // x_{t+1} = x_t - k x_{t-h} is stable iff 0 < k < 2 sin(pi / (2 (2h + 1))).
  const double k = 0.3;
  const DelaySystem s{Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Constant(1, 1, -k)};
  int expected = 0;
  while (k < 2 * std::sin(std::numbers::pi / (2 * (2 * (expected + 1) + 1)))) ++expected;
  const LinearDelayMargin m = LinearMargin(s, 20);
  EXPECT_EQ(m.margin.status, DelayMargin::Status::kOk);
  EXPECT_EQ(m.margin.h_max_steps, expected);
  for (const LinearProbe& p : m.probes) EXPECT_EQ(p.unstable_roots, LiftedUnstableRoots(s, p.h));
}

TEST(DelayMargin, SmallSystemCountsTheLiftedRoots) {
  // A lightly damped oscillator and a slow real mode, fed back through a delayed gain.
  Eigen::MatrixXd a(3, 3), b(3, 1), k(1, 3), remote(1, 3);
  const double r = 0.995, w = 0.2;
  a << r * std::cos(w), -r * std::sin(w), 0.0, r * std::sin(w), r * std::cos(w), 0.0, 0.0, 0.0,
      0.98;
  b << 0.0, 1.0, 0.5;
  k << 0.05, 0.4, 0.1;
  remote << 1.0, 1.0, 0.0;  // the third state is the node's own
  const DelaySystem s = DelayedFeedback(a, b, k, remote);
  for (int h = 0; h <= 30; ++h) {
    EXPECT_EQ(UnstableRootCount(s, h), LiftedUnstableRoots(s, h)) << "h = " << h;
  }
  const LinearDelayMargin m = LinearMargin(s, 30);
  ASSERT_EQ(m.margin.status, DelayMargin::Status::kOk);
  EXPECT_EQ(LiftedUnstableRoots(s, *m.margin.h_max_steps), 0);
  EXPECT_GT(LiftedUnstableRoots(s, *m.margin.h_max_steps + 1), 0);
}

TEST(DelayMargin, OwnEntriesAreUndelayed) {
  // A remote mask of zeros: nothing is delayed, A2 = 0 and A1 the closed loop A - B K.
  const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2), b = Eigen::MatrixXd::Ones(2, 1);
  const Eigen::MatrixXd k = Eigen::MatrixXd::Constant(1, 2, 0.25);
  const DelaySystem s = DelayedFeedback(a, b, k, Eigen::MatrixXd::Zero(1, 2));
  EXPECT_TRUE(s.a2.isZero());
  EXPECT_TRUE(s.a1.isApprox(a - b * k));
}

TEST(DelayMargin, BisectionFindsTheLastStableDelay) {
  EXPECT_EQ(BisectMargin([](int h) { return h <= 13; }, 100).h_max_steps, 13);
  EXPECT_EQ(BisectMargin([](int h) { return h <= 13; }, 100).status, DelayMargin::Status::kOk);
  EXPECT_EQ(BisectMargin([](int) { return true; }, 100).status, DelayMargin::Status::kBeyond);
  EXPECT_EQ(BisectMargin([](int) { return false; }, 100).status, DelayMargin::Status::kUnstable);
}

TEST(DelayMargin, ShippedGainOnTheDesignModelCountsTheLiftedRoots) {
  const std::string root = WADC_SOURCE_DIR;
  const Case c = LoadCase(root + "/scenarios/cases/ieee68.yaml");
  const LinearizedCase lc =
      LinearizeCase(c, ModelOrder::kFourth, ExciterChoice::kPaper, kControlStepS);
  const Eigen::MatrixXd k =
      LoadGain(root + "/scenarios/gains/vsc.csv", static_cast<int>(c.generators.size()),
               static_cast<int>(c.vscs.size()));
  const DelaySystem s = GainDelaySystem(lc, k);
  const LinearDelayMargin m = LinearMargin(s, 40);
  ASSERT_EQ(m.margin.status, DelayMargin::Status::kOk);
  const int margin = *m.margin.h_max_steps;
  for (int h : {1, 3, margin, margin + 1}) {
    EXPECT_EQ(UnstableRootCount(s, h), LiftedUnstableRoots(s, h)) << "h = " << h;
  }
  EXPECT_EQ(LiftedUnstableRoots(s, margin), 0);
  EXPECT_GT(LiftedUnstableRoots(s, margin + 1), 0);
}

}  // namespace
}  // namespace wadc
