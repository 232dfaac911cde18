#include <gtest/gtest.h>

#include <numbers>
#include <set>

#include "core/analysis/linear_model.hpp"
#include "core/analysis/modal_measures.hpp"
#include "core/analysis/power_flow.hpp"
#include "core/analysis/small_signal.hpp"
#include "core/models/grid_ode.hpp"
#include "tests/test_paths.hpp"

namespace wadc {
namespace {

struct Study {
  Case c;
  PowerFlowResult pf;
  std::shared_ptr<const MachineModel> model;
  LinearModel lin;
};

Study Linearize68() {
  Study s{LoadCase(test::Ieee68()), {}, nullptr, {}};
  s.pf = SolvePowerFlow(s.c);
  s.model = MakeMachineModel(s.c, s.pf, ModelOrder::kFourth, ExciterChoice::kPaper);
  s.lin = LinearizeFluxDecay(MakeGridOde(s.c, s.pf, s.model), NominalVscPower(s.c), 0.01);
  return s;
}

std::set<int> Areas(const Case& c, const std::vector<int>& group) {
  std::set<int> areas;
  for (int g : group) areas.insert(c.AreaOfGenerator(g));
  return areas;
}

TEST(SmallSignal, FrequencyAndDampingOfAKnownMode) {
  // A block with eigenvalues sigma +- j omega_d on the first generator's (delta, omega).
  const Study s = Linearize68();
  Eigen::MatrixXd a = -10.0 * Eigen::MatrixXd::Identity(64, 64);
  const double sigma = -0.3, omega_d = 2.0 * std::numbers::pi * 0.5;
  a.block<2, 2>(0, 0) << sigma, omega_d, -omega_d, sigma;
  const std::vector<Mode> modes = ModesInBand(AnalyzeModes(a, *s.model), 0.1, 2.0);
  ASSERT_EQ(modes.size(), 1u);
  EXPECT_NEAR(modes[0].freq_hz, 0.5, 1e-12);
  EXPECT_NEAR(modes[0].damping, 0.3 / std::hypot(0.3, omega_d), 1e-12);
  EXPECT_NEAR(modes[0].generator_participation(0), 1.0, 1e-9);
}

TEST(SmallSignal, DiscreteModesEqualContinuousOnes) {
  const Study s = Linearize68();
  const auto c = ModesInBand(AnalyzeModes(s.lin.ac, *s.model), 0.1, 2.0);
  const auto d = ModesInBand(AnalyzeDiscreteModes(s.lin.a, s.lin.dt_s, *s.model), 0.1, 2.0);
  ASSERT_EQ(c.size(), d.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    EXPECT_NEAR(std::abs(c[k].eigenvalue - d[k].eigenvalue), 0.0, 1e-8);
    EXPECT_NEAR((c[k].generator_participation - d[k].generator_participation).norm(), 0.0, 1e-6);
  }
}

// The four inter-area modes of the NETS-NYPS system in 0.3-0.8 Hz, with the known
// mode shapes: the slowest is NETS+NYPS against areas 3-5 and one is NETS against NYPS.
TEST(SmallSignal, InterAreaModesOf68BusSystem) {
  const Study s = Linearize68();
  int inter_area = 0;
  bool slowest_seen = false, nets_vs_nyps = false;
  for (const Mode& m : ModesInBand(AnalyzeModes(s.lin.ac, *s.model), 0.3, 0.8)) {
    const auto a = Areas(s.c, m.group_a), b = Areas(s.c, m.group_b);
    if (a.empty() || b.empty() || a == b || m.damping > 0.5) continue;
    ++inter_area;
    EXPECT_LT(std::abs(m.damping), 0.1) << m.freq_hz;  // lightly damped or slightly unstable
    if (!slowest_seen) {
      slowest_seen = true;
      EXPECT_TRUE((a.count(1) && !b.count(1) && b.count(3)) ||
                  (b.count(1) && !a.count(1) && a.count(3)))
          << "slowest inter-area mode at " << m.freq_hz << " Hz";
    }
    nets_vs_nyps |= (a == std::set<int>{1} && b == std::set<int>{2}) ||
                    (a == std::set<int>{2} && b == std::set<int>{1});
  }
  EXPECT_EQ(inter_area, 4);
  EXPECT_TRUE(nets_vs_nyps);
}

// An independent check of the 6th-order model: with no transient saliency (x_q = x'_q =
// x'_d) and its subtransient circuits made negligible (x'' -> x'_d, T'' -> 0), it reduces
// to the paper's 4th-order model, so its electromechanical modes must be the 4th order's.
TEST(SmallSignal, SixthOrderModelReducesToTheFourthOrderOne) {
  Case c = LoadCase(test::Ieee68());
  for (Generator& g : c.generators) {
    g.xq = g.xq_prime = g.xd_prime;
    g.xd_second = g.xq_second = g.xd_prime - 1e-5 * (g.xd_prime - g.xl);
    g.td0_second_s = g.tq0_second_s = 1e-4;
  }
  const LinearizedCase fourth = LinearizeCase(c, ModelOrder::kFourth, ExciterChoice::kPaper, 0.01);
  const LinearizedCase sixth = LinearizeCase(c, ModelOrder::kSixth, ExciterChoice::kPaper, 0.01);
  const auto modes4 = ModesInBand(AnalyzeModes(fourth.linear.ac, *fourth.model), 0.1, 2.0);
  const auto modes6 = AnalyzeModes(sixth.linear.ac, *sixth.model);
  ASSERT_GE(modes4.size(), 15u);
  for (const Mode& m : modes4) {
    double nearest = 1e9;
    for (const Mode& n : modes6) nearest = std::min(nearest, std::abs(n.eigenvalue - m.eigenvalue));
    EXPECT_LE(nearest, 1e-3 * std::abs(m.eigenvalue)) << m.freq_hz << " Hz";
  }
}

TEST(ModalMeasures, CascadeModeIsItsOwnStateAndReachedThroughTheOther) {
  // x1' = -x1 + x2, x2' = -2 x2 + u: the mode at -1 lives in x1 alone (v = e1), and the left
  // eigenvector w = (1, 1) (w' A = -w', w' v = 1) says u reaches it, through x2.
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << -1.0, 1.0, 0.0, -2.0;
  b << 0.0, 1.0;
  const ModeShape m = ShapeOfMode(a, -1.0);
  EXPECT_NEAR(std::abs(m.right(0)), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(m.right(1)), 0.0, 1e-9);
  EXPECT_NEAR(m.state_participation(0), 1.0, 1e-9);
  EXPECT_NEAR(ModalControllability(m, b)(0), 1.0, 1e-9);
}

TEST(ModalMeasures, OscillatorSharesItsModeEquallyAndScalesWithTheInput) {
  // A lightly damped oscillator: its complex mode sits in both states alike; an input column
  // twice as large is twice as controllable, whatever the eigenvectors' scaling.
  Eigen::MatrixXd a(2, 2), b(2, 2);
  const double sigma = -0.1, omega = 2.0;
  a << sigma, omega, -omega, sigma;
  b << 1.0, 2.0, 0.0, 0.0;
  const ModeShape m = ShapeOfMode(a, std::complex<double>(sigma, omega));
  EXPECT_NEAR(m.state_participation(0), 0.5, 1e-9);
  EXPECT_NEAR(m.state_participation(1), 0.5, 1e-9);
  EXPECT_NEAR(m.left.cwiseProduct(m.right).sum().real(), 1.0, 1e-9);
  const Eigen::VectorXd c = ModalControllability(m, b);
  EXPECT_NEAR(c(1), 2.0 * c(0), 1e-9);
}

}  // namespace
}  // namespace wadc
