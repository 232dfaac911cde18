#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "core/analysis/linear_model.hpp"
#include "core/analysis/power_flow.hpp"
#include "core/models/grid_ode.hpp"
#include "core/models/reduced_network.hpp"
#include "tests/test_paths.hpp"

namespace wadc {
namespace {

using Complex = std::complex<double>;

struct Operating {
  Case c;
  PowerFlowResult pf;
};

Operating Solve(const std::string& path) {
  Operating op{LoadCase(path), {}};
  op.pf = SolvePowerFlow(op.c);
  return op;
}

// With loads as admittances at the power-flow voltages, the reduced network must return
// exactly the generators' and VSCs' power-flow currents for the power-flow source voltages.
void ExpectKronPreservesInjections(const std::string& path) {
  const Operating op = Solve(path);
  const auto model = MakeMachineModel(op.c, op.pf, ModelOrder::kFourth, ExciterChoice::kPaper);
  const ReducedNetwork net(op.c, op.pf, model->source_impedance());
  const Eigen::VectorXcd v_bus = op.pf.Voltage();
  const int ng = model->num_generators(), nv = net.num_vscs();
  Eigen::VectorXcd v(ng + nv), expected(ng + nv);
  for (int g = 0; g < ng; ++g) {
    const int b = op.c.BusIndex(op.c.generators[g].bus);
    expected(g) = std::conj(Complex(op.pf.p_gen(b), op.pf.q_gen(b)) / v_bus(b));
    v(g) = v_bus(b) + model->source_impedance()(g) * expected(g);
  }
  for (int k = 0; k < nv; ++k) {
    const int b = op.c.BusIndex(op.c.vscs[k].bus);
    v(ng + k) = v_bus(b);
    expected(ng + k) = std::conj(Complex(op.c.vscs[k].p0, op.c.vscs[k].q0) / v_bus(b));
  }
  const Eigen::VectorXcd current = net.admittance() * v;
  EXPECT_LE((current - expected).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Kron, PreservesPowerFlowInjections68Bus) { ExpectKronPreservesInjections(test::Ieee68()); }
TEST(Kron, PreservesPowerFlowInjectionsSmallCase) { ExpectKronPreservesInjections(test::Wscc9()); }

// Row-scaled comparison: every entry within tol of the largest entry of its row.
void ExpectRowsClose(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric, double tol,
                     const char* what) {
  ASSERT_EQ(analytic.rows(), numeric.rows());
  ASSERT_EQ(analytic.cols(), numeric.cols());
  for (int r = 0; r < analytic.rows(); ++r) {
    const double scale = std::max(analytic.row(r).cwiseAbs().maxCoeff(), 1e-12);
    const double err = (analytic.row(r) - numeric.row(r)).cwiseAbs().maxCoeff();
    EXPECT_LE(err, tol * scale) << what << " row " << r;
  }
}

void ExpectAnalyticJacobianMatchesFiniteDifferences(const std::string& path) {
  const Operating op = Solve(path);
  const auto model = MakeMachineModel(op.c, op.pf, ModelOrder::kFourth, ExciterChoice::kPaper);
  const GridOde grid = MakeGridOde(op.c, op.pf, model);
  const Eigen::VectorXcd s_vsc = NominalVscPower(op.c);
  const LinearModel analytic = LinearizeFluxDecay(grid, s_vsc, 0.01);
  const LinearModel numeric = LinearizeNumerically(grid, s_vsc, 0.01, 1e-5);
  ExpectRowsClose(analytic.ac, numeric.ac, 1e-6, "A_c");
  ExpectRowsClose(analytic.bc, numeric.bc, 1e-6, "B_c");
}

TEST(Linearization, AnalyticJacobianMatchesFiniteDifferences68Bus) {
  ExpectAnalyticJacobianMatchesFiniteDifferences(test::Ieee68());
}
TEST(Linearization, AnalyticJacobianMatchesFiniteDifferencesSmallCase) {
  ExpectAnalyticJacobianMatchesFiniteDifferences(test::Wscc9());
}
TEST(Linearization, AnalyticJacobianMatchesFiniteDifferencesTwoArea) {
  ExpectAnalyticJacobianMatchesFiniteDifferences(test::SourcePath("scenarios/cases/two-area.yaml"));
}

TEST(Linearization, EquilibriumIsAFixedPoint) {
  const Operating op = Solve(test::Ieee68());
  for (ModelOrder order : {ModelOrder::kFourth, ModelOrder::kSixth}) {
    const auto model = MakeMachineModel(op.c, op.pf, order, ExciterChoice::kPaper);
    const GridOde grid = MakeGridOde(op.c, op.pf, model);
    const Eigen::VectorXd dx = grid.Derivatives(model->equilibrium(), {{}, NominalVscPower(op.c)});
    EXPECT_LE(dx.cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(Discretization, ZeroOrderHoldOfAFirstOrderLagIsExact) {
  // x' = -a x + b u: A = exp(-a dt), B = b (1 - exp(-a dt)) / a.
  LinearModel m;
  const double a = 3.0, b = 2.0, dt = 0.01;
  m.ac = Eigen::MatrixXd::Constant(1, 1, -a);
  m.bc = Eigen::MatrixXd::Constant(1, 1, b);
  Discretize(m, dt);
  EXPECT_NEAR(m.a(0, 0), std::exp(-a * dt), 1e-15);
  EXPECT_NEAR(m.b(0, 0), b * (1.0 - std::exp(-a * dt)) / a, 1e-15);
}

TEST(Discretization, MatchesTheMatrixExponentialOfThe68BusModel) {
  const Operating op = Solve(test::Ieee68());
  const auto model = MakeMachineModel(op.c, op.pf, ModelOrder::kFourth, ExciterChoice::kPaper);
  const LinearModel lin =
      LinearizeFluxDecay(MakeGridOde(op.c, op.pf, model), NominalVscPower(op.c), 0.01);
  // A = exp(A_c dt); B = sum over 1000 midpoint slices of exp(A_c s) B_c ds.
  EXPECT_LE((lin.a - (lin.ac * 0.01).exp()).cwiseAbs().maxCoeff(), 1e-10);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(lin.bc.rows(), lin.bc.cols());
  const int slices = 1000;
  const double ds = 0.01 / slices;
  const Eigen::MatrixXd step = (lin.ac * ds).exp();
  Eigen::MatrixXd phi = (lin.ac * ds / 2).exp();
  for (int k = 0; k < slices; ++k, phi = step * phi) b += phi * lin.bc * ds;
  EXPECT_LE((lin.b - b).cwiseAbs().maxCoeff(), 1e-6 * lin.b.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace wadc
