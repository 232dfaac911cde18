// The shipped designs are what they claim: for each gain of scenarios/gains, Rc as `wadc
// evaluate` prints it by default (the quadratic form of eq. 10 on the gain's own
// importance-thinned pool of 16 channel draws) equals Rc by its definition
// (tests/risk_by_definition.hpp) within 10 %, the definition's xi' drawn from every step of
// the same draws: the measure the thinned pool estimates.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include "core/control/structured_gain.hpp"
#include "core/learning/exact_design.hpp"
#include "core/learning/gain_evaluation.hpp"
#include "core/learning/training_problem.hpp"
#include "tests/risk_by_definition.hpp"
#include "tests/test_paths.hpp"

namespace wadc {
namespace {

// 128 runs of 16 starts and 16 inner draws per step: a standard error near 2.5 % (x0 carries
// most of a run's variance: the start's response is 81 to 93 % of Rc).
test::DefinitionOptions Counts() {
  test::DefinitionOptions o;
  o.runs = 128;
  o.starts = 16;
  o.inner = 16;
  o.threads = 2;
  return o;
}

std::string Text(const Estimate& e) {
  std::ostringstream out;
  out << std::setprecision(4) << e.mean << " +- " << e.standard_error;
  return out.str();
}

class ShippedDesign : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedDesign, RiskByDefinitionEqualsWhatEvaluatePrints) {
  const TrainingScenario s = EvaluationScenario(test::Ieee68(), EvaluationSettings{});
  const LinearizedCase lc = DesignModel(s);
  const int ng = static_cast<int>(lc.grid.generators.size());
  const Eigen::MatrixXd k = LoadGain(test::SourcePath("scenarios/gains/" + GetParam() + ".csv"), ng,
                                     static_cast<int>(lc.grid.vscs.size()));
  const GapPool thinned = ScenarioGapPool(s, lc, k);
  const Estimate quadratic = RiskWithError(ScenarioProblem(s, lc.linear, ng, nullptr), thinned, k);
  TrainingScenario every_step = s;
  every_step.statistics_kept_per_run = static_cast<int>(std::lround(s.window_s / s.step_s));
  const GapPool pool = ScenarioGapPool(every_step, lc, k);
  ASSERT_TRUE(pool.covariance == thinned.covariance) << "not the same channel draws";
  const Estimate by_definition =
      test::RiskByDefinition(ScenarioProblem(s, lc.linear, ng, &pool), k, Counts());
  const std::string pair = GetParam() + ": Rc by definition " + Text(by_definition) +
                           ", wadc evaluate " + Text(quadratic) + " (jackknife)";
  std::cout << pair << '\n';
  EXPECT_LT(by_definition.standard_error, 0.04 * by_definition.mean) << pair;
  EXPECT_NEAR(quadratic.mean, by_definition.mean, 0.1 * by_definition.mean) << pair;
}

INSTANTIATE_TEST_SUITE_P(Gains, ShippedDesign,
                         ::testing::Values("sg", "sg-risk", "vsc", "vsc-risk", "vsc-risk-offline"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& ch : name) ch = ch == '-' ? '_' : ch;
                           return name;
                         });

}  // namespace
}  // namespace wadc
