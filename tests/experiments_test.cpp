// Section V's building blocks: the delay-compensated baseline, the test sets, the measures.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>

#include "core/control/delay_compensator.hpp"
#include "core/error.hpp"
#include "core/experiments/scenario_runs.hpp"
#include "core/experiments/sweep.hpp"
#include "core/experiments/swing_measures.hpp"
#include "core/experiments/test_sets.hpp"
#include "core/models/network.hpp"
#include "core/simulation/scenario.hpp"
#include "core/simulation/simulation.hpp"
#include "tests/test_paths.hpp"

namespace wadc {
namespace {

using ::testing::HasSubstr;

std::string Temp(const std::string& name, const std::string& text) {
  return test::TempForThisTest(name, text);
}

// Loading the scenario at `path` fails with an InputError saying `message`.
void ExpectRejected(const std::string& path, const std::string& message) {
  try {
    LoadScenario(path);
    ADD_FAILURE() << path << " was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(message));
  }
}

// The VSC design on the linear design model through links of up to 0.1 s, with the delay
// compensator of the given estimation error.
std::string CompensatedLinearScenario(double max_relative_error) {
  return Temp("dc.yaml",
              "case: " + test::Ieee68() + "\n" +
                  "plant: {model: linear}\nhorizon_s: 3\nseed: 5\n"
                  "gain: " +
                  test::SourcePath("scenarios/gains/vsc.csv") +
                  "\n"
                  "channel: {max_delay_s: 0.1, seed: 9}\n"
                  "delay_compensator: {max_relative_error: " +
                  std::to_string(max_relative_error) +
                  ", seed: 4}\n"
                  "disturbances:\n"
                  "  - {type: impulse, channel: exciter, generators: all, amplitude: 1.0, "
                  "random: true}\n");
}

// The largest delay of any link, in steps: a bound on every node's prediction horizon.
int LongestLink(const Scenario& s) {
  const ChannelModel links = ScenarioLinks(s);
  return *std::max_element(links.delay_steps.begin(), links.delay_steps.end());
}

TEST(DelayCompensator, ExactEstimatesGiveTheUndelayedLawOnTheLinearPlant) {
  const Scenario s = LoadScenario(CompensatedLinearScenario(0.0));
  const int d = LongestLink(s);
  ASSERT_GE(d, 5) << "the draw should give links of several steps";
  const Trajectory traj = Simulate(s);
  ASSERT_TRUE(traj.failure.empty()) << traj.failure;
  const Eigen::MatrixXd k = FullGain(s);
  double worst = 0.0, scale = 0.0;
  // From step D + 1 on, the impulse at step 0 is behind every prediction's start.
  for (std::size_t t = d + 1; t < traj.inputs.size(); ++t) {
    const Eigen::VectorXd undelayed = -k * traj.steps[t].wadc_state;
    worst = std::max(worst, (traj.inputs[t] - undelayed).cwiseAbs().maxCoeff());
    scale = std::max(scale, undelayed.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(scale, 1e-3);
  EXPECT_LT(worst, 1e-10 * scale);
}

TEST(DelayCompensator, WithoutItOrWithWrongEstimatesTheLawIsNotTheUndelayedOne) {
  for (const bool compensated : {false, true}) {
    Scenario s = LoadScenario(CompensatedLinearScenario(0.3));
    s.has_delay_compensator = compensated;
    const Trajectory traj = Simulate(s);
    const Eigen::MatrixXd k = FullGain(s);
    double worst = 0.0, scale = 0.0;
    for (std::size_t t = LongestLink(s) + 1; t < traj.inputs.size(); ++t) {
      const Eigen::VectorXd undelayed = -k * traj.steps[t].wadc_state;
      worst = std::max(worst, (traj.inputs[t] - undelayed).cwiseAbs().maxCoeff());
      scale = std::max(scale, undelayed.cwiseAbs().maxCoeff());
    }
    EXPECT_GT(worst, 1e-4 * scale) << (compensated ? "30 % estimation error" : "no compensator");
  }
}

TEST(DelayCompensator, EstimatesStayWithinTheRelativeError) {
  ChannelModel channel = SampleChannel(16, 0.1, 0.01, 0.0, 3);
  const std::vector<int> estimate = EstimatedDelaySteps(channel, {0.15, 8});
  bool any_off = false;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const int h = channel.delay_steps[i];
    EXPECT_LE(std::abs(estimate[i] - h), 0.15 * h + 0.5) << "link " << i;  // rounded to steps
    any_off = any_off || estimate[i] != h;
  }
  EXPECT_TRUE(any_off);
  EXPECT_EQ(EstimatedDelaySteps(channel, {0.0, 8}), channel.delay_steps);
}

TEST(DelayCompensator, RequiresAChannelWithDelays) {
  const std::string path =
      Temp("nochannel.yaml", "case: " + test::Ieee68() +
                                 "\nhorizon_s: 1\ndelay_compensator: {max_relative_error: 0.15}\n");
  ExpectRejected(path, "nochannel.yaml: delay_compensator");
}

// ------------------------------------------------------------------ the channel's slot losses

TEST(Channel, SlotLossesDropEveryLinkAtOnce) {
  ChannelModel link = SampleChannel(16, 0.0, 0.01, 0.2, 11);
  ChannelModel slot = link;
  slot.slot_losses = true;
  int lost_slots = 0, mixed_link_steps = 0;
  constexpr int kSteps = 2000;
  for (long t = 0; t < kSteps; ++t) {
    const bool first = PacketLost(slot, 0, 0, t);
    lost_slots += first;
    int link_lost = 0;
    for (int node = 0; node < 19; ++node) {
      for (int g = 0; g < 16; ++g) {
        ASSERT_EQ(PacketLost(slot, node, g, t), first);
        link_lost += PacketLost(link, node, g, t);
      }
    }
    mixed_link_steps += link_lost > 0 && link_lost < 19 * 16;
  }
  EXPECT_NEAR(lost_slots / double(kSteps), 0.2, 0.03);  // 3.4 standard errors
  EXPECT_GT(mixed_link_steps, kSteps * 9 / 10);
}

// ------------------------------------------------------------------ operating points

TEST(OperatingPoint, AnOutageThatSplitsTheGridIsRefused) {
  const Case grid = LoadCase(test::Ieee68());
  // Every branch at G1's bus: taking them all out leaves it an island.
  std::string branches;
  const int bus = grid.generators[0].bus;
  for (const Branch& b : grid.branches) {
    if (b.from != bus && b.to != bus) continue;
    branches += (branches.empty() ? "" : ", ") + std::string("{from: ") + std::to_string(b.from) +
                ", to: " + std::to_string(b.to) + ", circuit: " + std::to_string(b.circuit) + "}";
  }
  const std::string path = Temp(
      "island.yaml", "case: " + test::Ieee68() +
                         "\nhorizon_s: 1\noperating_point:\n  branches_out: [" + branches + "]\n");
  ExpectRejected(path, "island.yaml: operating_point.branches_out: the outage splits");
}

TEST(OperatingPoint, TheEquilibriumAfterAnOutageStaysPut) {
  const std::string path = Temp(
      "outage.yaml", "case: " + test::Ieee68() +
                         "\nhorizon_s: 2\noperating_point:\n"
                         "  vsc_power_percent: [5, -5, 3]\n"
                         "  branches_out: [{from: 61, to: 36, circuit: 1}, {from: 53, to: 47}]\n");
  const Scenario s = LoadScenario(path);
  EXPECT_EQ(s.branches_out.size(), 2u);
  EXPECT_EQ(s.grid.branches.size() + 2, LoadCase(test::Ieee68()).branches.size());
  EXPECT_LT(s.power_flow.max_mismatch_pu, 1e-8);
  const Trajectory traj = Simulate(s);
  ASSERT_TRUE(traj.failure.empty());
  double drift = 0.0;
  for (const PlantOutputs& o : traj.steps)
    drift = std::max(drift, o.wadc_state.cwiseAbs().maxCoeff());
  EXPECT_LT(drift, 1e-6) << "the re-solved power flow is the plant's equilibrium";
}

// ------------------------------------------------------------------ test sets

TEST(TestSets, SeededAndReproducible) {
  const Case grid = LoadCase(test::Ieee68());
  TestSetSpec spec{"delay-0.06", TestSetSpec::Kind::kDelay, 0.06};
  spec.count = 20;
  const TestSet a = GenerateTestSet(grid, spec), b = GenerateTestSet(grid, spec);
  ASSERT_EQ(a.scenarios.size(), 20u);
  std::set<int> seeds;
  for (std::size_t n = 0; n < a.scenarios.size(); ++n) {
    EXPECT_EQ(TestScenarioYaml(spec, a.scenarios[n], "c.yaml"),
              TestScenarioYaml(spec, b.scenarios[n], "c.yaml"));
    seeds.insert(a.scenarios[n].seed);
    for (double h : a.scenarios[n].delays_s) {
      EXPECT_GE(h, 0.0);
      EXPECT_LE(h, 0.06 + 1e-12);
      EXPECT_NEAR(h / 0.01, std::round(h / 0.01), 1e-9) << "delays on the step grid";
    }
  }
  EXPECT_EQ(seeds.size(), 20u) << "each scenario its own disturbance";
  spec.seed = 2;
  EXPECT_NE(TestScenarioYaml(spec, GenerateTestSet(grid, spec).scenarios[0], "c.yaml"),
            TestScenarioYaml(spec, a.scenarios[0], "c.yaml"));
}

// Scenario t of `spec` as the written file loads it (its case the shipped IEEE 68-bus).
Scenario LoadedScenario(const TestSetSpec& spec, const TestScenario& t) {
  return LoadScenario(
      Temp(spec.name + "." + t.name + ".yaml", TestScenarioYaml(spec, t, test::Ieee68())));
}

// Common random numbers across the levels of a study: its sets share the seed.
TEST(TestSets, DelayLevelsArePairedScenarioByScenario) {
  const Case grid = LoadCase(test::Ieee68());
  TestSetSpec low{"delay-0.06", TestSetSpec::Kind::kDelay, 0.06};
  TestSetSpec high{"delay-0.30", TestSetSpec::Kind::kDelay, 0.30};
  low.count = high.count = 10;
  low.seed = high.seed = 7;
  const TestSet a = GenerateTestSet(grid, low), b = GenerateTestSet(grid, high);
  ASSERT_EQ(a.scenarios.size(), b.scenarios.size());
  // d = round(u h / step) step, so |d / h - u| <= step / (2 h) at each level.
  const double tolerance =
      low.step_s / (2 * low.max_delay_s) + high.step_s / (2 * high.max_delay_s);
  for (std::size_t n = 0; n < a.scenarios.size(); ++n) {
    const TestScenario &x = a.scenarios[n], &y = b.scenarios[n];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.seed, y.seed) << x.name << ": the same disturbance";
    EXPECT_EQ(x.delay_fractions, y.delay_fractions) << x.name;
    ASSERT_EQ(x.delays_s.size(), 16u);
    for (std::size_t i = 0; i < x.delays_s.size(); ++i) {
      EXPECT_NEAR(x.delays_s[i] / low.max_delay_s, y.delays_s[i] / high.max_delay_s, tolerance)
          << x.name << " link " << i;
    }
    const Scenario sx = LoadedScenario(low, x), sy = LoadedScenario(high, y);
    ASSERT_EQ(sx.disturbances.pulses.size(), sy.disturbances.pulses.size());
    for (std::size_t k = 0; k < sx.disturbances.pulses.size(); ++k) {
      EXPECT_EQ(sx.disturbances.pulses[k].value_pu, sy.disturbances.pulses[k].value_pu);
    }
  }
  EXPECT_NE(a.scenarios[0].seed, a.scenarios[1].seed) << "each scenario its own disturbance";
}

// Two loss levels: the same channel seed, so a packet lost at the smaller p is lost at the
// larger (PacketLost thresholds one uniform number per link and step by p).
TEST(TestSets, LossLevelsShareTheirDrawsMonotonically) {
  const Case grid = LoadCase(test::Ieee68());
  TestSetSpec small{"pl-2.5", TestSetSpec::Kind::kPacketLoss, 0.1};
  TestSetSpec large{"pl-10", TestSetSpec::Kind::kPacketLoss, 0.1};
  small.loss_probability = 0.025;
  large.loss_probability = 0.10;
  small.count = large.count = 3;
  const TestSet a = GenerateTestSet(grid, small), b = GenerateTestSet(grid, large);
  ASSERT_EQ(a.scenarios.size(), b.scenarios.size());
  for (std::size_t n = 0; n < a.scenarios.size(); ++n) {
    EXPECT_EQ(a.scenarios[n].delays_s, b.scenarios[n].delays_s);
    const ChannelModel x = ScenarioLinks(LoadedScenario(small, a.scenarios[n]));
    const ChannelModel y = ScenarioLinks(LoadedScenario(large, b.scenarios[n]));
    EXPECT_EQ(x.seed, y.seed) << a.scenarios[n].name;
    EXPECT_EQ(x.delay_steps, y.delay_steps);
    long lost_small = 0, lost_large = 0;
    for (long t = 0; t < 500; ++t) {
      for (int node = 0; node < 19; ++node) {
        for (int g = 0; g < 16; ++g) {
          const bool at_small = PacketLost(x, node, g, t), at_large = PacketLost(y, node, g, t);
          if (at_small) ASSERT_TRUE(at_large) << "node " << node << " link " << g << " step " << t;
          lost_small += at_small;
          lost_large += at_large;
        }
      }
    }
    EXPECT_GT(lost_large, lost_small) << "p = 0.10 loses packets p = 0.025 keeps";
  }
}

TEST(TestSets, WrittenScenariosLoadWithTheirDraws) {
  const Case grid = LoadCase(test::Ieee68());
  TestSetSpec spec{"pl", TestSetSpec::Kind::kPacketLoss, 0.1};
  spec.loss_probability = 0.05;
  spec.count = 3;
  const TestSet set = GenerateTestSet(grid, spec);
  const auto dir = std::filesystem::temp_directory_path() / "wadc_tests" / "TestSets.written";
  std::filesystem::remove_all(dir);
  WriteTestSet(set, test::Ieee68(), dir.string());
  for (const TestScenario& t : set.scenarios) {
    const Scenario s = LoadScenario((dir / (t.name + ".yaml")).string());
    EXPECT_EQ(s.seed, static_cast<std::uint64_t>(t.seed));
    const ChannelModel links = ScenarioLinks(s);
    ASSERT_EQ(links.delay_steps.size(), 16u);
    for (int i = 0; i < 16; ++i) EXPECT_EQ(links.delay_steps[i], std::lround(t.delays_s[i] / 0.01));
    EXPECT_DOUBLE_EQ(links.loss_probability[0], 0.05);
    EXPECT_EQ(s.disturbances.pulses.size(), 16u);
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "index.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "set.json"));
  std::filesystem::remove_all(dir);
}

TEST(TestSets, OperatingPointsStayConnectedAndWithinTheirPerturbation) {
  const Case grid = LoadCase(test::Ieee68());
  TestSetSpec spec{"op-10", TestSetSpec::Kind::kOperatingPoint, 0.1};
  spec.vsc_perturbation_percent = 10.0;
  spec.count = 30;
  const TestSet set = GenerateTestSet(grid, spec);
  EXPECT_EQ(set.scenarios.size() + set.not_converged.size(), 30u);
  for (const TestScenario& t : set.scenarios) {
    ASSERT_GE(t.branches_out.size(), 1u);
    ASSERT_LE(t.branches_out.size(), 3u);
    std::vector<int> out;
    for (const Branch& b : t.branches_out) out.push_back(grid.BranchIndex(b.from, b.to, b.circuit));
    EXPECT_TRUE(Connected(grid, {out, {}})) << t.name;
    for (double p : t.vsc_power_percent) EXPECT_LE(std::abs(p), 10.0);
  }
}

// ------------------------------------------------------------------ sweeps

TEST(Sweep, AKilledRunResumesWithoutRedoingFinishedRuns) {
  const auto dir = std::filesystem::temp_directory_path() / "wadc_tests" / "Sweep.resume";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::vector<SweepJob> jobs;
  for (int n = 0; n < 3; ++n) {
    const std::string file = (dir / ("s" + std::to_string(n) + ".yaml")).string();
    std::ofstream(file)
        << "case: " << test::Ieee68() << "\nplant: {model: linear}\nhorizon_s: 0.5\nseed: " << n + 1
        << "\ndisturbances:\n  - {type: impulse, channel: exciter, generators: all, "
        << "amplitude: 1.0, random: true}\n";
    for (int d = 0; d < 2; ++d)
      jobs.push_back({"delay", "set", 0.1, "s" + std::to_string(n), file, d});
  }
  const Case grid = LoadCase(test::Ieee68());
  const std::vector<DesignUnderTest> designs = {
      {"no-WADC", "", Eigen::MatrixXd(), std::nullopt},
      {"VSC", "vsc.csv", LoadGain(test::SourcePath("scenarios/gains/vsc.csv"), 16, 3),
       std::nullopt}};
  const std::string csv = (dir / "delay.csv").string();
  // What a kill leaves: one finished row (marked by its wall time) and one torn mid-line.
  std::ofstream(csv + ".partial")
      << "delay,set,0.1,s0,no-WADC,1,0,0.5,1,0,1,0,0,0,0,0,inf,,,12345.000\n"
      << "delay,set,0.1,s0,VSC,1,0";
  SweepOptions options;
  options.threads = 2;
  EXPECT_EQ(RunSweep(jobs, designs, options, csv), 5);
  EXPECT_FALSE(std::filesystem::exists(csv + ".partial"));
  const std::string table = test::ReadFile(csv);
  EXPECT_THAT(table,
              HasSubstr("delay,set,0.1,s0,no-WADC,1,0,0.5,1,0,1,0,0,0,0,0,inf,,,12345.000\n"));
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 7);  // header + 6 runs
  EXPECT_THAT(table, HasSubstr("delay,set,0.1,s0,VSC,1,0,0.5,"))
      << "the torn run redone, to the end";
  EXPECT_EQ(RunSweep(jobs, designs, options, csv), 0) << "a finished table is not redone";
  // A design added to the study: only its runs are done, the finished ones stand.
  std::vector<DesignUnderTest> more = designs;
  more.push_back({"VSC-again", "vsc.csv", designs[1].gain, std::nullopt});
  for (int n = 0; n < 3; ++n) {
    jobs.push_back({"delay", "set", 0.1, "s" + std::to_string(n), jobs[2 * n].scenario_file, 2});
  }
  EXPECT_EQ(RunSweep(jobs, more, options, csv), 3);
  const std::string grown = test::ReadFile(csv);
  EXPECT_EQ(std::count(grown.begin(), grown.end(), '\n'), 10);  // header + 9 runs
  EXPECT_THAT(grown,
              HasSubstr("delay,set,0.1,s0,no-WADC,1,0,0.5,1,0,1,0,0,0,0,0,inf,,,12345.000\n"));
  std::filesystem::remove_all(dir);
}

// The order in which runs finish (scenario workers answer as they go) changes no row and not
// the table's order: only wall_s, a measured time, may differ.
TEST(Sweep, RunsFinishedInAnyOrderGiveTheTableOfInProcessRuns) {
  const auto dir = std::filesystem::temp_directory_path() / "wadc_tests" / "Sweep.order";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "s0.yaml").string();
  std::ofstream(file)
      << "case: " << test::Ieee68() << "\nplant: {model: linear}\nhorizon_s: 0.3\nseed: 7\n"
      << "disturbances:\n  - {type: impulse, channel: exciter, generators: all, amplitude: 1.0, "
      << "random: true}\n";
  const std::vector<DesignUnderTest> designs = {
      {"no-WADC", "", Eigen::MatrixXd(), std::nullopt},
      {"VSC", "vsc.csv", LoadGain(test::SourcePath("scenarios/gains/vsc.csv"), 16, 3),
       std::nullopt}};
  const std::vector<SweepJob> jobs = {{"delay", "set", 0.1, "s0", file, 0},
                                      {"delay", "set", 0.1, "s0", file, 1}};
  SweepOptions options;
  const auto without_wall = [](std::string table) {
    return std::regex_replace(table, std::regex(",[0-9.]+\n"), "\n");
  };
  RunSweep(jobs, designs, options, (dir / "in_order.csv").string());
  std::vector<int> order;
  options.runs = [&](const std::vector<SweepRun>& runs, double r, int watched,
                     const RunDone& done) {
    for (int n = static_cast<int>(runs.size()) - 1; n >= 0; --n) {
      order.push_back(n);
      done(n, RunDesign(LoadScenario(runs[n].scenario_file), *runs[n].design, r, watched));
    }
  };
  EXPECT_EQ(RunSweep(jobs, designs, options, (dir / "reversed.csv").string()), 2);
  EXPECT_EQ(order, (std::vector<int>{1, 0}));
  EXPECT_EQ(without_wall(test::ReadFile((dir / "reversed.csv").string())),
            without_wall(test::ReadFile((dir / "in_order.csv").string())));
  std::filesystem::remove_all(dir);
}

// ------------------------------------------------------------------ measures

TEST(Measures, MsfdOfTheSystemFrequencyOfAKnownSignal) {
  // Every rotor at the same speed deviation 2 pi 0.01 sin(2 pi t) rad/s: the centre of
  // inertia moves by 0.01 sin(2 pi t) Hz, whose mean square over whole periods is 0.01^2/2.
  const Case grid = LoadCase(test::Ieee68());
  Trajectory traj;
  constexpr int kSteps = 400;  // 4 periods of 1 Hz at 0.01 s
  for (int t = 0; t <= kSteps; ++t) {
    PlantOutputs o;
    o.time_s = 0.01 * t;
    o.wadc_state = Eigen::VectorXd::Zero(64);
    for (int g = 0; g < 16; ++g)
      o.wadc_state(4 * g + 1) = 2 * M_PI * 0.01 * std::sin(2 * M_PI * o.time_s);
    o.bus_frequency_hz = Eigen::VectorXd::Constant(16, grid.frequency_hz);
    traj.steps.push_back(o);
    if (t < kSteps) traj.inputs.push_back(Eigen::VectorXd::Zero(19));
  }
  const TrajectoryMetrics m = Measure(traj, grid);
  EXPECT_NEAR(m.msfd_coi_hz2, 0.5e-4, 1e-12);
  EXPECT_NEAR(m.max_coi_deviation_hz, 0.01, 1e-12);
}

}  // namespace
}  // namespace wadc

namespace wadc {
namespace {

// A damped swing e^{-sigma t} sin(omega t) after a first-sample kick of 10 (the impulse's
// own step): the peak is the swing's, not the kick's, and the swing settles into the band b
// when its envelope reaches it, ln(1/b)/sigma, within the half period before.
TEST(SwingMeasures, PeakSkipsTheKickAndSettlingFollowsTheEnvelope) {
  const double sigma = 0.5, omega = 2.0 * M_PI * 0.6, dt = 0.01;
  const int n = 3000;
  Eigen::VectorXd time_s(n), f(n);
  for (int t = 0; t < n; ++t) {
    time_s(t) = (t + 1) * dt;
    f(t) = std::exp(-sigma * time_s(t)) * std::sin(omega * time_s(t));
  }
  f(0) = 10.0;
  const double peak = SwingPeak(time_s, f);
  const double t_peak = std::atan(omega / sigma) / omega;  // where the swing's derivative is 0
  EXPECT_NEAR(peak, std::exp(-sigma * t_peak) * std::sin(omega * t_peak), 1e-3);
  const double band = 0.02 * peak;
  const double envelope_s = std::log(1.0 / band) / sigma;
  const double settled = SettlingTime(time_s, f, band);
  EXPECT_LE(settled, envelope_s + dt);
  EXPECT_GE(settled, envelope_s - M_PI / omega);
  Eigen::VectorXd kicked_at_the_end = f;
  kicked_at_the_end(n - 1) = 1.0;
  EXPECT_TRUE(std::isinf(SettlingTime(time_s, kicked_at_the_end, band)));
  EXPECT_TRUE(std::isnan(SwingPeak(time_s, f, 1e3)));  // nothing that late
}

}  // namespace
}  // namespace wadc
