#include <gtest/gtest.h>

#include "core/analysis/linear_model.hpp"
#include "core/analysis/power_flow.hpp"
#include "core/analysis/riccati.hpp"
#include "core/learning/channel_statistics.hpp"
#include "core/learning/training_problem.hpp"
#include "core/models/grid_ode.hpp"
#include "core/models/plant.hpp"
#include "core/simulation/scenario.hpp"
#include "core/simulation/simulation.hpp"
#include "tests/test_paths.hpp"

namespace wadc {
namespace {

struct Operating {
  Case c;
  PowerFlowResult pf;
};

Operating Solve68() {
  Operating op{LoadCase(test::Ieee68()), {}};
  op.pf = SolvePowerFlow(op.c);
  return op;
}

// With no disturbance the plant must stay at the power-flow equilibrium for 20 s. The open
// loop is unstable (Re lambda up to +0.78/s), so this also checks that the equilibrium is
// refined to round-off: a residual of 1e-10 would grow past the bound.
void ExpectFlatStart(ModelOrder order, ExciterChoice exciters) {
  const Operating op = Solve68();
  const auto model = MakeMachineModel(op.c, op.pf, order, exciters);
  NonlinearPlant plant(op.c, op.pf, model, {});
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(plant.num_inputs());
  double drift = 0.0, frequency_error = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    plant.Step(u);
    drift = std::max(drift, (plant.outputs().state - model->equilibrium()).cwiseAbs().maxCoeff());
    frequency_error = std::max(frequency_error,
                               (plant.outputs().bus_frequency_hz.array() - 60.0).abs().maxCoeff());
  }
  EXPECT_NEAR(plant.time_s(), 20.0, 1e-12);
  EXPECT_LE(drift, 1e-8);
  EXPECT_LE(frequency_error, 1e-8);
}

TEST(Plant, FlatStartSixthOrder) { ExpectFlatStart(ModelOrder::kSixth, ExciterChoice::kPaper); }
TEST(Plant, FlatStartSixthOrderDataExciters) {
  ExpectFlatStart(ModelOrder::kSixth, ExciterChoice::kData);
}
TEST(Plant, FlatStartFourthOrder) { ExpectFlatStart(ModelOrder::kFourth, ExciterChoice::kPaper); }

// Largest deviation of the linear model from the nonlinear 4th-order plant over 3 s after
// a speed kick of `kick` rad/s on G1 and G14 (open loop: the deviations stay small over
// this horizon although some modes grow), relative to the peak deviation.
struct Agreement {
  double error, peak;
};

Agreement CompareLinearAndNonlinear(double kick) {
  const Operating op = Solve68();
  const auto model = MakeMachineModel(op.c, op.pf, ModelOrder::kFourth, ExciterChoice::kPaper);
  const LinearModel lin =
      LinearizeFluxDecay(MakeGridOde(op.c, op.pf, model), NominalVscPower(op.c), 0.01);
  DisturbanceSchedule d;
  d.kicks = {{0, kick, 0.0}, {13, -kick, 0.0}};
  PlantOptions tight;
  tight.relative_tolerance = 1e-10;
  tight.absolute_tolerance = 1e-12;
  NonlinearPlant plant(op.c, op.pf, model, d, tight);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(64);
  x(4 * 0 + 1) = kick;
  x(4 * 13 + 1) = -kick;
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(plant.num_inputs());
  Agreement r{0.0, 0.0};
  for (int k = 0; k < 300; ++k) {
    plant.Step(u);
    x = lin.a * x;
    r.error = std::max(r.error, (plant.outputs().wadc_state - x).cwiseAbs().maxCoeff());
    r.peak = std::max(r.peak, x.cwiseAbs().maxCoeff());
  }
  return r;
}

TEST(Plant, LinearModelMatchesNonlinearPlantToSecondOrder) {
  const Agreement small = CompareLinearAndNonlinear(0.01);
  const Agreement twice = CompareLinearAndNonlinear(0.02);
  EXPECT_LE(small.error, 0.01 * small.peak);
  // The linearization error is quadratic in the disturbance.
  const double ratio = twice.error / small.error;
  EXPECT_GT(ratio, 3.5);
  EXPECT_LT(ratio, 4.5);
}

// Closed loop over 20 s: under a stabilizing LQR gain (DARE, Q = I, R = 100 I) both the
// discrete linear model and the nonlinear 4th-order plant answer exciter impulses on every
// generator; the linear model must track the plant within 1 % of the peak deviation.
TEST(Plant, LinearModelMatchesNonlinearPlantInClosedLoop) {
  const Operating op = Solve68();
  const auto model = MakeMachineModel(op.c, op.pf, ModelOrder::kFourth, ExciterChoice::kPaper);
  const LinearModel lin =
      LinearizeFluxDecay(MakeGridOde(op.c, op.pf, model), NominalVscPower(op.c), 0.01);
  const Eigen::MatrixXd k = LqrGain(lin.a, lin.b, Eigen::MatrixXd::Identity(64, 64),
                                    100.0 * Eigen::MatrixXd::Identity(19, 19));
  DisturbanceSchedule d;
  Eigen::VectorXd pulse = Eigen::VectorXd::Zero(19);
  for (int g = 0; g < 16; ++g) {
    pulse(g) = (g % 2 ? 0.05 : -0.05) * (1.0 + 0.1 * g);
    d.pulses.push_back({InputPulse::Channel::kExciterReference, g, pulse(g), 0.0, 0.01});
  }
  PlantOptions tight;
  tight.relative_tolerance = 1e-10;
  tight.absolute_tolerance = 1e-12;
  NonlinearPlant plant(op.c, op.pf, model, d, tight);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(64);
  double error = 0.0, peak = 0.0;
  for (int t = 0; t < 2000; ++t) {
    plant.Step(-k * plant.outputs().wadc_state);
    x = lin.a * x + lin.b * (-k * x + (t == 0 ? pulse : Eigen::VectorXd::Zero(19)));
    error = std::max(error, (plant.outputs().wadc_state - x).cwiseAbs().maxCoeff());
    peak = std::max(peak, x.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(peak, 1e-3);
  EXPECT_LE(error, 0.01 * peak);
  EXPECT_LE(x.cwiseAbs().maxCoeff(), 0.05 * peak);  // and the gain really stabilizes
}

// `plant: {model: linear}` through the scenario, the WAMS channel and the control law is the
// design model x_{t+1} = A x_t + B (-K x_t + pulse_t), step for step.
// The linear plant under the VSC gain, no channel, a 0.1 pu impulse on every exciter at t = 0.
Scenario LinearImpulseScenario(const std::string& name, int horizon_s) {
  return LoadScenario(test::WriteTemp(
      name + ".yaml", "case: " + test::Ieee68() +
                          "\nplant: {model: linear}\nhorizon_s: " + std::to_string(horizon_s) +
                          "\ngain: " + test::SourcePath("scenarios/gains/vsc.csv") +
                          "\ndisturbances:\n  - {type: impulse, channel: exciter, generators: all, "
                          "amplitude: 0.1}\n"));
}

LinearModel DesignModel68() {
  return LinearizeCase(LoadCase(test::Ieee68()), ModelOrder::kFourth, ExciterChoice::kPaper, 0.01)
      .linear;
}

TEST(Plant, LinearPlantScenarioIsTheDesignModel) {
  const Scenario s = LinearImpulseScenario("linear_plant", 3);
  const Trajectory traj = Simulate(s);
  ASSERT_TRUE(traj.failure.empty()) << traj.failure;
  const LinearModel lin = DesignModel68();
  const Eigen::MatrixXd k = FullGain(s);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(64);
  double error = 0.0, peak = 0.0;
  for (std::size_t t = 0; t + 1 < traj.steps.size(); ++t) {
    Eigen::VectorXd u = -k * x;
    if (t == 0) u.head(16).array() += 0.1;
    x = lin.a * x + lin.b * u;
    error = std::max(error, (traj.steps[t + 1].wadc_state - x).cwiseAbs().maxCoeff());
    peak = std::max(peak, x.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(peak, 1e-3);
  EXPECT_LE(error, 1e-12 * peak);
}

// Through an ideal channel the control is -K x exactly, so the perturbation of eq. 7 read
// back from the trajectory CSV is zero after the impulse of step 0.
TEST(Plant, IdealChannelLeavesNoPerturbation) {
  const Scenario s = LinearImpulseScenario("linear_ideal", 2);
  const Trajectory traj = Simulate(s);
  const std::string csv = test::WriteTemp("linear_ideal.csv", "");
  WriteTrajectoryCsv(csv, s, traj);
  const Eigen::MatrixXd states = ReadTrajectoryStates(csv, s.grid);
  ASSERT_EQ(states.cols(), static_cast<Eigen::Index>(traj.steps.size()));
  for (std::size_t t = 0; t < traj.steps.size(); ++t) {
    ASSERT_LE((states.col(t) - traj.steps[t].wadc_state).cwiseAbs().maxCoeff(),
              1e-15 * (1.0 + traj.steps[t].wadc_state.cwiseAbs().maxCoeff()));
  }
  const Eigen::MatrixXd xi = PerturbationSamples(DesignModel68(), FullGain(s), states, 1);
  EXPECT_EQ(xi.cols(), states.cols() - 2);
  EXPECT_LE(xi.cwiseAbs().maxCoeff(), 1e-12 * states.cwiseAbs().maxCoeff());
  EXPECT_GT(states.cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Plant, LinearPlantRefusesANetworkEvent) {
  const std::string path = test::WriteTemp(
      "linear_fault.yaml",
      "case: " + test::Ieee68() +
          "\nplant: {model: linear}\nhorizon_s: 1\ndisturbances:\n  - {type: fault, "
          "bus: 29, start_s: 0.1, clear_s: 0.15, reactance_pu: 0.0001}\n");
  try {
    Simulate(LoadScenario(path));
    FAIL() << "a fault on the linear plant ran";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "linear_fault.yaml: plant.model: linear: the linear plant has no network"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace wadc
