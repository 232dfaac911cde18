#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <complex>

#include "core/analysis/power_flow.hpp"
#include "core/error.hpp"
#include "core/io/case.hpp"
#include "core/models/network.hpp"
#include "tests/test_paths.hpp"

namespace wadc {
namespace {

using Complex = std::complex<double>;

// Power balance at every bus from branch flows summed one by one (pi model with the tap
// on the from side), independent of the admittance-matrix code.
Eigen::VectorXcd InjectionsFromBranchFlows(const Case& c, const Eigen::VectorXcd& v) {
  Eigen::VectorXcd s = Eigen::VectorXcd::Zero(v.size());
  for (const Branch& br : c.branches) {
    const int f = c.BusIndex(br.from), t = c.BusIndex(br.to);
    const Complex z(br.r, br.x);
    const Complex a = std::polar(br.tap, br.shift_deg * M_PI / 180.0);
    const Complex vf_ideal = v(f) / a;  // from-bus voltage after the ideal transformer
    const Complex i_series = (vf_ideal - v(t)) / z;
    const Complex i_from = (i_series + Complex(0, br.b / 2) * vf_ideal) / std::conj(a);
    const Complex i_to = -i_series + Complex(0, br.b / 2) * v(t);
    s(f) += v(f) * std::conj(i_from);
    s(t) += v(t) * std::conj(i_to);
  }
  for (int i = 0; i < v.size(); ++i) {
    s(i) += std::norm(v(i)) * std::conj(Complex(c.buses[i].g_shunt, c.buses[i].b_shunt));
  }
  return s;
}

void ExpectBalanced(const Case& c, const PowerFlowResult& pf) {
  EXPECT_LE(pf.max_mismatch_pu, 1e-10);
  const Eigen::VectorXcd s = InjectionsFromBranchFlows(c, pf.Voltage());
  for (int i = 0; i < static_cast<int>(c.buses.size()); ++i) {
    const Complex net(pf.p_gen(i) - pf.p_load(i) + pf.p_vsc(i),
                      pf.q_gen(i) - pf.q_load(i) + pf.q_vsc(i));
    EXPECT_NEAR(std::abs(s(i) - net), 0.0, 1e-9) << "bus " << c.buses[i].id;
    if (c.buses[i].type != BusType::kPQ) {
      EXPECT_NEAR(pf.vm(i), c.buses[i].vm, 1e-12);
    }
  }
}

TEST(PowerFlow, Ieee68BalancesEveryBus) {
  const Case c = LoadCase(test::Ieee68());
  const PowerFlowResult pf = SolvePowerFlow(c);
  ExpectBalanced(c, pf);
  // The VSCs inject 1 pu each at buses 20, 42 and 54; the slack G13 balances the rest.
  EXPECT_DOUBLE_EQ(pf.p_vsc(c.BusIndex(42)), 1.0);
  const double load = pf.p_load.sum(), gen = pf.p_gen.sum(), vsc = pf.p_vsc.sum();
  EXPECT_GT(gen + vsc - load, 0.0);  // losses are positive
  EXPECT_LT(gen + vsc - load, 0.05 * load);
}

TEST(PowerFlow, SmallCaseBalances) {
  const Case c = LoadCase(test::Wscc9());
  ExpectBalanced(c, SolvePowerFlow(c));
}

TEST(PowerFlow, NonConvergenceIsAnErrorThatSaysWhere) {
  Case c = LoadCase(test::Wscc9());
  for (Bus& b : c.buses) b.p_load *= 40.0;  // far beyond the network's transfer limit
  try {
    SolvePowerFlow(c);
    FAIL() << "an infeasible power flow converged";
  } catch (const SolverError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("did not converge"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("at bus"));
  }
}

TEST(Network, InjectionJacobianMatchesFiniteDifferences) {
  const Case c = LoadCase(test::Wscc9());
  const Eigen::MatrixXcd y = BusAdmittance(c);
  const Eigen::VectorXcd v = SolvePowerFlow(c).Voltage();
  const InjectionJacobian j = PowerInjectionJacobian(y, v);
  const double h = 1e-7;
  for (int k = 0; k < v.size(); ++k) {
    Eigen::VectorXcd vp = v, vm = v;
    vp(k) *= std::polar(1.0, h);
    vm(k) *= std::polar(1.0, -h);
    const Eigen::VectorXcd fd_angle = (PowerInjection(y, vp) - PowerInjection(y, vm)) / (2 * h);
    EXPECT_LE((fd_angle - j.d_angle.col(k)).cwiseAbs().maxCoeff(), 1e-6);
    vp = v;
    vm = v;
    vp(k) *= 1.0 + h / std::abs(v(k));
    vm(k) *= 1.0 - h / std::abs(v(k));
    const Eigen::VectorXcd fd_mag = (PowerInjection(y, vp) - PowerInjection(y, vm)) / (2 * h);
    EXPECT_LE((fd_mag - j.d_magnitude.col(k)).cwiseAbs().maxCoeff(), 1e-6);
  }
}

}  // namespace
}  // namespace wadc
