// What a receiver admits from a topic against who owns it (process/payload_checks.hpp), on
// the shipped 68-bus launch scenario: no DDS.
#include "process/payload_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "comm/wams_profiles.hpp"
#include "core/simulation/simulation.hpp"

namespace wadc::process {
namespace {

using R = Refusal;

const Scenario& Launch() {
  static const Scenario s =
      comm::LoadRunScenario(WADC_SOURCE_DIR "/scenarios/launch/equivalence.yaml");
  return s;
}

// The oldest a step may be: the agents' silence bound, max(10 s, 10 deadlines), in steps.
long LagSteps(const Scenario& s) {
  return std::lround(std::max(10.0, 10.0 * s.launch.command_deadline_s) / s.step_s);
}

int FirstSgOfArea(const Scenario& s, int area_id) {
  return AreaAgentSpec(s, area_id).pmu_generators.front();
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(CommandChecks, AdmitOnlyTheNodesOfTheTopicsAgent) {
  const Scenario& s = Launch();
  CommandChecks area3(s, AreaAgentSpec(s, 3), true);
  EXPECT_EQ(area3.Check(FirstSgOfArea(s, 1), 10, 0.1, 10), R::kNotOwned);
  EXPECT_EQ(area3.Check(FirstSgOfArea(s, 3), 10, 0.1, 10), std::nullopt);
  const int vsc_node = static_cast<int>(s.grid.generators.size());
  EXPECT_EQ(area3.Check(vsc_node, 10, 0.1, 10), R::kNotOwned);
  CommandChecks vsc(s, VscAgentSpec(s, s.grid.vscs.front().id), true);
  EXPECT_EQ(vsc.Check(vsc_node, 10, 0.1, 10), std::nullopt);
  EXPECT_EQ(vsc.Check(-1, 10, 0.1, 10), R::kMalformed);
  EXPECT_EQ(vsc.Check(vsc_node + static_cast<int>(s.grid.vscs.size()), 10, 0.1, 10), R::kMalformed);
}

TEST(CommandChecks, NoStepAfterGridSimsNorLongPast) {
  const Scenario& s = Launch();
  const int l = FirstSgOfArea(s, 2);
  CommandChecks c(s, AreaAgentSpec(s, 2), true);
  const long t = 3000;
  EXPECT_EQ(c.Check(l, t + 1, 0.1, t), R::kOutOfWindow);  // not measured yet
  EXPECT_EQ(c.Check(l, t, 0.1, t), std::nullopt);
  EXPECT_EQ(c.Check(l, t - LagSteps(s), 0.1, t), std::nullopt);  // late, not impossible
  EXPECT_EQ(c.Check(l, t - LagSteps(s) - 1, 0.1, t), R::kOutOfWindow);
  // Before the first step: any step of the run's horizon.
  CommandChecks fresh(s, AreaAgentSpec(s, 2), true);
  EXPECT_EQ(fresh.Check(l, 0, 0.1, -1), std::nullopt);
  EXPECT_EQ(fresh.Check(l, -1, 0.1, -1), R::kOutOfWindow);
  EXPECT_EQ(fresh.Check(l, NumSteps(s), 0.1, -1), R::kOutOfWindow);
}

TEST(CommandChecks, OneFiniteBoundedCommandPerNodeAndStep) {
  const Scenario& s = Launch();
  const int l = FirstSgOfArea(s, 4);
  CommandChecks c(s, AreaAgentSpec(s, 4), true);
  EXPECT_EQ(c.Check(l, 5, kNaN, 5), R::kNotFinite);
  EXPECT_EQ(c.Check(l, 5, -2 * kHugeMagnitude, 5), R::kHuge);
  EXPECT_EQ(c.Check(l, 5, kHugeMagnitude, 5), std::nullopt);  // refused ones took no turn
  EXPECT_EQ(c.Check(l, 5, 0.1, 5), R::kFlood);
  EXPECT_EQ(c.Check(l, 4, 0.1, 5), std::nullopt);
}

TEST(CommandChecks, OffRefuseOnlyWhatTheSolverCannotTake) {
  const Scenario& s = Launch();
  CommandChecks off(s, AreaAgentSpec(s, 3), false);
  const int l = FirstSgOfArea(s, 1);
  EXPECT_EQ(off.Check(l, 99, 1e9, 10), std::nullopt);
  EXPECT_EQ(off.Check(l, 99, 1e9, 10), std::nullopt);
  EXPECT_EQ(off.Check(l, 10, kNaN, 10), R::kNotFinite);
  EXPECT_EQ(off.Check(-3, 10, 0.0, 10), R::kMalformed);
}

TEST(PmuChecks, AdmitOnlyTheTopicsAreaAndItsSgs) {
  const Scenario& s = Launch();
  PmuChecks area1(s, 1, true);
  const double x[4] = {0.1, 0.0, 0.0, 0.0};
  EXPECT_EQ(area1.CheckFrame(2, 10, 10), R::kWrongArea);
  EXPECT_EQ(area1.CheckFrame(1, 10, 10), std::nullopt);
  EXPECT_EQ(area1.CheckSample(FirstSgOfArea(s, 2), 10, x, true, 10), R::kOtherArea);
  EXPECT_EQ(area1.CheckSample(FirstSgOfArea(s, 1), 10, x, true, 10), std::nullopt);
  EXPECT_EQ(area1.CheckSample(static_cast<int>(s.grid.generators.size()), 10, x, true, 10),
            R::kMalformed);
}

TEST(PmuChecks, AFrameMayBeAheadOfTheAgentByACommandDeadline) {
  Scenario s = Launch();
  for (const double deadline_s : {2.0, 0.05, 0.001}) {
    s.launch.command_deadline_s = deadline_s;
    const long lead = std::max(1L, std::lround(deadline_s / s.step_s));  // at least a step
    PmuChecks c(s, 5, true);
    EXPECT_EQ(c.CheckFrame(5, 10 + lead, 10), std::nullopt) << deadline_s;
    EXPECT_EQ(c.CheckFrame(5, 11 + lead, 10), R::kOutOfWindow) << deadline_s;
    EXPECT_EQ(c.CheckFrame(5, 10 - LagSteps(s) - 1, 10), R::kOutOfWindow) << deadline_s;
  }
}

TEST(PmuChecks, ValuesFlaggedValidMustBeFiniteAndBoundedAndOncePerStep) {
  const Scenario& s = Launch();
  PmuChecks c(s, 3, true);
  const int g = FirstSgOfArea(s, 3);
  const double nan[4] = {kNaN, kNaN, kNaN, kNaN};
  const double huge[4] = {0.0, 0.0, 0.0, 2 * kHugeMagnitude};
  const double x[4] = {0.1, 0.0, 0.0, 0.0};
  EXPECT_EQ(c.CheckSample(g, 7, nan, true, 7), R::kNotFinite);
  EXPECT_EQ(c.CheckSample(g, 7, huge, true, 7), R::kHuge);
  EXPECT_EQ(c.CheckSample(g, 7, nan, false, 7), std::nullopt);  // the PMU's own verdict
  EXPECT_EQ(c.CheckSample(g, 7, x, true, 7), R::kFlood);
  EXPECT_EQ(c.CheckSample(g, 8, x, true, 7), std::nullopt);
}

TEST(RefusalCounts, CountPerSourceAndReasonAndSayWhenFirst) {
  RefusalCounts counts;
  EXPECT_TRUE(counts.Add("wadc/control/command/area-3", R::kNotOwned));
  EXPECT_FALSE(counts.Add("wadc/control/command/area-3", R::kNotOwned));
  EXPECT_TRUE(counts.Add("wadc/control/command/area-3", R::kFlood));
  EXPECT_TRUE(counts.Add("wadc/wams/pmu/area-1", R::kNotOwned));
  EXPECT_EQ(counts.count("wadc/control/command/area-3", R::kNotOwned), 2);
  EXPECT_EQ(counts.count("wadc/wams/pmu/area-2", R::kNotOwned), 0);
  const nlohmann::json j = counts.Json();
  EXPECT_EQ(j["wadc/control/command/area-3"]["not_owned"], 2);
  EXPECT_EQ(j["wadc/wams/pmu/area-1"]["not_owned"], 1);
  const nlohmann::json sum = SumRefusals({j, j, nullptr});
  EXPECT_EQ(sum["wadc/control/command/area-3"]["flood"], 2);
  EXPECT_EQ(RefusalLine(SumRefusals({})), "");
  EXPECT_EQ(RefusalLine(nlohmann::json{{"wadc/wams/pmu/area-1", {{"flood", 3}}}}),
            "refused: wadc/wams/pmu/area-1 flood 3");
}

TEST(PayloadChecksOn, OffOnlyByTheTestOnlySwitch) {
  unsetenv("WADC_TEST_ONLY_NO_PAYLOAD_CHECKS");
  EXPECT_TRUE(PayloadChecksOn());
  setenv("WADC_TEST_ONLY_NO_PAYLOAD_CHECKS", "0", 1);
  EXPECT_TRUE(PayloadChecksOn());
  setenv("WADC_TEST_ONLY_NO_PAYLOAD_CHECKS", "1", 1);
  EXPECT_FALSE(PayloadChecksOn());
  unsetenv("WADC_TEST_ONLY_NO_PAYLOAD_CHECKS");
}

}  // namespace
}  // namespace wadc::process
