#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/control/structured_gain.hpp"
#include "core/error.hpp"
#include "core/io/matrix_io.hpp"
#include "core/simulation/scenario.hpp"
#include "core/simulation/simulation.hpp"
#include "tests/test_paths.hpp"

namespace wadc {
namespace {

using ::testing::HasSubstr;

// A temp file private to the running test (ctest runs tests in parallel processes).
std::string Temp(const std::string& name, const std::string& text) {
  return test::TempForThisTest(name, text);
}

// A scenario on the IEEE 68-bus case with `body` after the case line.
std::string OnIeee68(const std::string& body) { return "case: " + test::Ieee68() + "\n" + body; }

// ------------------------------------------------------------------ shipped files

// Kundur's two-area case: its fault, cleared, leaves the plant in synchronism under the
// structured LQR gain (a gain on the case's WAMS pattern that damps the inter-area mode).
TEST(Scenario, TwoAreaFaultRidesThroughUnderItsGain) {
  const Scenario s = LoadScenario(test::SourcePath("scenarios/two-area/fault.yaml"));
  EXPECT_EQ(s.grid.generators.size(), 4u);
  const Trajectory t = Simulate(s);
  EXPECT_EQ(t.failure, "");
  EXPECT_EQ(static_cast<int>(t.steps.size()), NumSteps(s) + 1);
}

TEST(Scenario, EveryShippedScenarioLoads) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(test::SourcePath("scenarios/simulate"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    try {
      const Scenario s = LoadScenario(entry.path().string());
      EXPECT_EQ(s.grid.generators.size(), 16u);
      EXPECT_LT(s.power_flow.max_mismatch_pu, 1e-6);
      const DisturbanceSchedule& d = s.disturbances;
      EXPECT_GT(d.pulses.size() + d.kicks.size() + d.network_events.size(), 0u)
          << "an example without a disturbance";
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
  }
  EXPECT_GE(count, 6);
}

TEST(Scenario, DefaultsAndPaths) {
  const std::string path = Temp("defaults.yaml", OnIeee68("horizon_s: 2\n"));
  const Scenario s = LoadScenario(path);
  EXPECT_EQ(s.model, ModelOrder::kSixth);
  EXPECT_EQ(s.exciters, ExciterChoice::kPaper);
  EXPECT_DOUBLE_EQ(s.horizon_s, 2.0);
  EXPECT_DOUBLE_EQ(s.step_s, 0.01);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_TRUE(s.gain_file.empty());
  EXPECT_TRUE(s.vsc_power_percent.empty());
  EXPECT_TRUE(s.disturbances.pulses.empty());
  // Relative paths are relative to the scenario file, absolute ones stay.
  const std::string with_gain = Temp("gain_path.yaml", OnIeee68("horizon_s: 1\ngain: k/K.csv\n"));
  const auto gain_dir = std::filesystem::path(with_gain).parent_path() / "k";
  std::filesystem::create_directories(gain_dir);
  WriteMatrixCsv((gain_dir / "K.csv").string(), Eigen::MatrixXd::Zero(16, 64));
  const Scenario g = LoadScenario(with_gain);
  EXPECT_EQ(g.gain.rows(), 16);
  EXPECT_EQ(std::filesystem::path(g.gain_file),
            std::filesystem::path(with_gain).parent_path() / "k" / "K.csv");
  EXPECT_EQ(g.case_file, test::Ieee68());
  const Scenario shipped = LoadScenario(test::SourcePath("scenarios/simulate/fault.yaml"));
  EXPECT_EQ(std::filesystem::path(shipped.case_file),
            std::filesystem::path(test::Ieee68()).lexically_normal());
}

// ------------------------------------------------------------------ bad input

// Loading `text` must fail with an InputError naming the file and every part.
void ExpectRejected(const std::string& text, const std::vector<std::string>& parts) {
  const std::string path = Temp("bad_scenario.yaml", text);
  try {
    LoadScenario(path);
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path)) << text;
    for (const auto& part : parts) EXPECT_THAT(e.what(), HasSubstr(part)) << text;
  }
}

// A 1 s scenario with one disturbance.
std::string WithDisturbance(const std::string& disturbance) {
  return OnIeee68("horizon_s: 1\ndisturbances:\n  - " + disturbance + "\n");
}

TEST(Scenario, RejectsUnknownNames) {
  ExpectRejected(WithDisturbance("{type: mechanical_power, generator: G17, delta_pu: 1}"),
                 {"disturbances[0].generator", "unknown generator 'G17'"});
  ExpectRejected(
      WithDisturbance("{type: impulse, channel: speed, generators: [G1, G99], amplitude: 1}"),
      {"disturbances[0].generators[1]", "unknown generator 'G99'"});
  ExpectRejected(WithDisturbance("{type: load_step, bus: 99, delta_p: 1}"),
                 {"disturbances[0].bus", "unknown bus 99"});
  ExpectRejected(WithDisturbance("{type: fault, bus: 0, start_s: 0.1, clear_s: 0.2, "
                                 "reactance_pu: 0.001}"),
                 {"disturbances[0].bus", "unknown bus 0"});
  ExpectRejected(WithDisturbance("{type: vsc_power, vsc: V4, percent: 10}"),
                 {"disturbances[0].vsc", "unknown VSC 'V4'"});
  // 1-2 is no branch; 61-36 has two circuits, not three.
  ExpectRejected(WithDisturbance("{type: line_outage, branches: [{from: 1, to: 2}]}"),
                 {"disturbances[0].branches[0]", "no such branch", test::Ieee68()});
  ExpectRejected(WithDisturbance("{type: line_outage, branches: [{from: 36, to: 61}, "
                                 "{from: 61, to: 36, circuit: 3}]}"),
                 {"disturbances[0].branches[1]", "no such branch"});
  ExpectRejected(WithDisturbance("{type: fault, bus: 29, start_s: 0.1, clear_s: 0.2, "
                                 "reactance_pu: 0.001, trip: [{from: 28, to: 30}]}"),
                 {"disturbances[0].trip[0]", "no such branch"});
}

TEST(Scenario, RejectsBadTimes) {
  ExpectRejected(WithDisturbance("{type: load_step, bus: 21, delta_p: 1, start_s: -0.1}"),
                 {"disturbances[0].start_s", "expected a number >= 0"});
  ExpectRejected(WithDisturbance("{type: load_step, bus: 21, delta_p: 1, start_s: 1.5}"),
                 {"disturbances[0].start_s", "after the horizon"});
  ExpectRejected(WithDisturbance("{type: line_outage, branches: [{from: 53, to: 47}], "
                                 "duration_s: 0}"),
                 {"disturbances[0].duration_s", "positive"});
  ExpectRejected(WithDisturbance("{type: fault, bus: 29, start_s: 0.5, clear_s: 0.4, "
                                 "reactance_pu: 0.001}"),
                 {"disturbances[0].clear_s", "expected clear_s > start_s"});
  ExpectRejected(WithDisturbance("{type: fault, bus: 29, start_s: 0.5, clear_s: 0.5, "
                                 "reactance_pu: 0.001}"),
                 {"disturbances[0].clear_s", "expected clear_s > start_s"});
  ExpectRejected(OnIeee68("step_s: 0.01\n"), {"horizon_s", "missing"});
  ExpectRejected(OnIeee68("horizon_s: 0\n"), {"horizon_s", "positive"});
  ExpectRejected(OnIeee68("horizon_s: 1\nstep_s: -0.01\n"), {"step_s", "positive"});
  ExpectRejected(OnIeee68("horizon_s: 1\nchannel: {max_delay_s: 0.1, delays_s: [0]}\n"),
                 {"channel", "either max_delay_s or delays_s"});
  ExpectRejected(OnIeee68("horizon_s: 1\nchannel: {max_delay_s: -0.1}\n"),
                 {"channel.max_delay_s", ">= 0"});
  ExpectRejected(OnIeee68("horizon_s: 1\nchannel: {delays_s: [0.1, 0.2]}\n"),
                 {"channel.delays_s", "one delay per SG"});
  ExpectRejected(OnIeee68("horizon_s: 1\nchannel: {max_delay_s: 0.1, loss: 1.5}\n"),
                 {"channel.loss", "probability"});
}

TEST(Scenario, RejectsUnknownTypesFieldsAndValues) {
  ExpectRejected(WithDisturbance("{type: fualt, bus: 29}"),
                 {"disturbances[0].type", "expected impulse, mechanical_power", "'fualt'"});
  ExpectRejected(WithDisturbance("{bus: 29}"), {"disturbances[0].type", "missing"});
  ExpectRejected(WithDisturbance("{type: load_step, bus: 21, delta_p: 1, duraton_s: 1}"),
                 {"disturbances[0].duraton_s", "unknown field"});
  ExpectRejected(WithDisturbance("{type: line_outage, branches: [{from: 53, to: 47, "
                                 "circuits: 1}]}"),
                 {"disturbances[0].branches[0].circuits", "unknown field"});
  ExpectRejected(WithDisturbance("{type: impulse, channel: voltage, generators: all, "
                                 "amplitude: 1}"),
                 {"disturbances[0].channel", "expected exciter, mechanical or speed"});
  ExpectRejected(WithDisturbance("{type: impulse, channel: speed, generators: G1, "
                                 "amplitude: 1}"),
                 {"disturbances[0].generators", "expected a list"});
  ExpectRejected(WithDisturbance("{type: impulse, channel: speed, generators: all, "
                                 "amplitude: 1, random: maybe}"),
                 {"disturbances[0].random", "expected true or false"});
  ExpectRejected(WithDisturbance("{type: fault, bus: 29, start_s: 0.1, clear_s: 0.2, "
                                 "reactance_pu: 0}"),
                 {"disturbances[0].reactance_pu", "positive"});
  ExpectRejected(WithDisturbance("{type: load_step, bus: 21, delta_p: lots}"),
                 {"disturbances[0].delta_p", "expected a number"});
  ExpectRejected(OnIeee68("horizon_s: 1\nhorizon: 2\n"), {"horizon", "unknown field"});
  ExpectRejected(OnIeee68("horizon_s: 1\nplant: {model: 5th}\n"),
                 {"plant.model", "expected 6th, 4th or linear"});
  ExpectRejected(OnIeee68("horizon_s: 1\nplant: {model: 4th, exciters: data}\n"),
                 {"plant.exciters", "4th-order"});
  ExpectRejected(OnIeee68("horizon_s: 1\nseed: -3\n"), {"seed", "non-negative"});
  ExpectRejected(OnIeee68("horizon_s: 1\noperating_point: {vsc_power_percent: [10, 20]}\n"),
                 {"operating_point.vsc_power_percent", "one value per VSC (3)"});
  ExpectRejected(OnIeee68("horizon_s: 1\noperating_point: {vsc_power_percent: [10, 20, 30, 40]}\n"),
                 {"operating_point.vsc_power_percent", "one value per VSC (3)"});
  ExpectRejected(OnIeee68("horizon_s: 1\noperating_point: {vsc_percent: [0, 0, 0]}\n"),
                 {"operating_point.vsc_percent", "unknown field"});
}

TEST(Scenario, LaunchScheduling) {
  EXPECT_EQ(LoadScenario(Temp("plain.yaml", OnIeee68("horizon_s: 1\n"))).launch.fifo_priority, 0);
  const std::string fifo = "horizon_s: 1\nlaunch: {scheduling: {policy: fifo}}\n";
  EXPECT_EQ(LoadScenario(Temp("fifo.yaml", OnIeee68(fifo))).launch.fifo_priority, 10);
  const std::string at_30 = "horizon_s: 1\nlaunch: {scheduling: {policy: fifo, priority: 30}}\n";
  EXPECT_EQ(LoadScenario(Temp("fifo30.yaml", OnIeee68(at_30))).launch.fifo_priority, 30);
  const std::string named_default =
      "horizon_s: 1\nlaunch: {scheduling: {policy: default, priority: 30}}\n";
  EXPECT_EQ(LoadScenario(Temp("default.yaml", OnIeee68(named_default))).launch.fifo_priority, 0);
  ExpectRejected(OnIeee68("horizon_s: 1\nlaunch: {scheduling: {policy: rr}}\n"),
                 {"launch.scheduling.policy", "expected default or fifo"});
  ExpectRejected(OnIeee68("horizon_s: 1\nlaunch: {scheduling: {policy: fifo, priority: 0}}\n"),
                 {"launch.scheduling.priority", "[1, 99]"});
  ExpectRejected(OnIeee68("horizon_s: 1\nlaunch: {scheduling: {policy: fifo, priority: 100}}\n"),
                 {"launch.scheduling.priority", "[1, 99]"});
  ExpectRejected(OnIeee68("horizon_s: 1\nlaunch: {scheduling: {policy: fifo, nice: 3}}\n"),
                 {"launch.scheduling.nice", "unknown field"});
}

// Lockstep waits for every command unless a deadline study asks otherwise; realtime is never
// strict (its commands are the freshest at the tick).
TEST(Scenario, LaunchLockstep) {
  const LaunchOptions plain = LoadScenario(Temp("plain.yaml", OnIeee68("horizon_s: 1\n"))).launch;
  EXPECT_TRUE(plain.strict());
  const std::string deadline = "horizon_s: 1\nlaunch: {lockstep: deadline, restart_timeout_s: 5}\n";
  const LaunchOptions d = LoadScenario(Temp("deadline.yaml", OnIeee68(deadline))).launch;
  EXPECT_FALSE(d.strict());
  EXPECT_EQ(d.restart_timeout_s, 5.0);
  const std::string realtime = "horizon_s: 1\nlaunch: {mode: realtime}\n";
  EXPECT_FALSE(LoadScenario(Temp("realtime.yaml", OnIeee68(realtime))).launch.strict());
  ExpectRejected(OnIeee68("horizon_s: 1\nlaunch: {lockstep: loose}\n"),
                 {"launch.lockstep", "expected strict or deadline"});
  ExpectRejected(OnIeee68("horizon_s: 1\nlaunch: {restart_timeout_s: 0}\n"),
                 {"launch.restart_timeout_s"});
}

TEST(Scenario, LaunchHosts) {
  const std::string two =
      "horizon_s: 1\nlaunch:\n  hosts:\n"
      "    - {name: grid, address: 10.0.0.1, processes: [grid_sim, vsc-V1]}\n"
      "    - {name: a1, address: 10.0.0.2, processes: [area-1]}\n";
  const Scenario s = LoadScenario(Temp("hosts.yaml", OnIeee68(two)));
  ASSERT_EQ(s.launch.hosts.size(), 2u);
  EXPECT_EQ(s.launch.hosts[1].name, "a1");
  EXPECT_EQ(s.launch.hosts[1].address, "10.0.0.2");
  EXPECT_EQ(s.launch.hosts[0].processes, (std::vector<std::string>{"grid_sim", "vsc-V1"}));
  const auto with = [](const std::string& host) {
    return OnIeee68("horizon_s: 1\nlaunch:\n  hosts:\n    - " + host + "\n");
  };
  ExpectRejected(with("{name: grid, address: 10.0.0.300, processes: [grid_sim]}"),
                 {"launch.hosts[0].address", "expected an IPv4 address", "'10.0.0.300'"});
  ExpectRejected(with("{name: grid, address: grid.example, processes: [grid_sim]}"),
                 {"launch.hosts[0].address", "expected an IPv4 address"});
  ExpectRejected(with("{name: grid, address: 10.0.0.1, processes: []}"),
                 {"launch.hosts[0].processes", "expected the processes"});
  ExpectRejected(with("{name: grid, address: 10.0.0.1}"), {"launch.hosts[0].processes"});
  ExpectRejected(with("{name: grid, address: 10.0.0.1, processes: [grid_sim], port: 7400}"),
                 {"launch.hosts[0].port", "unknown field"});
  ExpectRejected(with("{name: g, address: 10.0.0.1, processes: [grid_sim]}\n"
                      "    - {name: g, address: 10.0.0.2, processes: [area-1]}"),
                 {"launch.hosts[1].name", "'g' names two hosts"});
}

TEST(Scenario, AttacksAndSampleChecks) {
  const std::string text =
      "horizon_s: 10\nattacks:\n"
      "  - {type: false_data, kind: bias, generator: G5, start_s: 1, end_s: 2, bias: [0, 0.01, 0, "
      "0]}\n"
      "  - {type: false_data, kind: ramp, generator: G6, start_s: 1, rate_per_s: [0, 0.1, 0, 0]}\n"
      "  - {type: false_data, kind: replay, generator: G7, start_s: 2, end_s: 4, lag_s: 1.5}\n"
      "  - {type: denial_of_service, generator: G10, start_s: 3, end_s: 5}\n"
      "  - {type: timestamp, generator: G11, start_s: 3, end_s: 5, offset_s: -0.2}\n"
      "sample_checks: {max_abs: [3.2, 0.05, 1, 10], wait_time_s: 0.129}\n";
  const Scenario s = LoadScenario(Temp("attacks.yaml", OnIeee68(text)));
  ASSERT_EQ(s.attacks.size(), 5u);
  EXPECT_EQ(s.attacks[0].kind, WamsAttack::Kind::kBias);
  EXPECT_EQ(s.attacks[0].generator, 4);
  EXPECT_EQ(s.attacks[0].first_step, 100);
  EXPECT_EQ(s.attacks[0].last_step, 199);  // [start_s, end_s)
  EXPECT_DOUBLE_EQ(s.attacks[1].amount(1), 0.1 * 0.01) << "a rate per second, added per step";
  EXPECT_EQ(s.attacks[1].last_step, 999) << "to the horizon by default";
  EXPECT_EQ(s.attacks[2].steps, 150);
  EXPECT_EQ(s.attacks[3].kind, WamsAttack::Kind::kDenial);
  EXPECT_EQ(s.attacks[4].steps, -20);
  EXPECT_DOUBLE_EQ(s.sample_checks.max_abs(1), 0.05);
  EXPECT_EQ(s.sample_checks.max_change_per_step(0), SampleChecks::kNone);
  EXPECT_EQ(s.sample_checks.wait_steps, 12) << "0.129 s in whole 0.01 s steps, rounded down";
  EXPECT_EQ(LoadScenario(Temp("no_wait.yaml", OnIeee68("horizon_s: 1\n"))).sample_checks.wait_steps,
            SampleChecks::kNoWait);
  const auto attack = [](const std::string& a) {
    return OnIeee68("horizon_s: 10\nattacks:\n  - " + a + "\n");
  };
  ExpectRejected(
      attack("{type: jamming, generator: G5}"),
      {"attacks[0].type", "expected false_data, denial_of_service or timestamp", "'jamming'"});
  ExpectRejected(attack("{type: false_data, kind: spoof, generator: G5}"),
                 {"attacks[0].kind", "bias, ramp or replay"});
  ExpectRejected(attack("{type: denial_of_service, generator: G17}"),
                 {"attacks[0].generator", "unknown generator"});
  ExpectRejected(attack("{type: denial_of_service, generator: G5, start_s: 3, end_s: 2}"),
                 {"attacks[0].end_s", "expected end_s > start_s"});
  ExpectRejected(attack("{type: false_data, kind: bias, generator: G5, bias: [1, 2]}"),
                 {"attacks[0].bias", "expected 4 numbers"});
  ExpectRejected(attack("{type: false_data, kind: replay, generator: G5, lag_s: 0.001}"),
                 {"attacks[0].lag_s", "at least one step"});
  ExpectRejected(attack("{type: denial_of_service, generator: G5, bias: [0, 0, 0, 0]}"),
                 {"attacks[0].bias", "unknown field"});
  ExpectRejected(OnIeee68("horizon_s: 1\nsample_checks: {max_abs: [1, 0, 1, 1]}\n"),
                 {"sample_checks.max_abs", "expected bounds > 0"});
  ExpectRejected(OnIeee68("horizon_s: 1\nsample_checks: {wait_time_s: -0.1}\n"),
                 {"sample_checks.wait_time_s", "expected a number >= 0"});
}

TEST(Scenario, RejectsMissingCaseFile) {
  const std::string path = Temp("missing_case.yaml", "case: no_such_case.yaml\nhorizon_s: 1\n");
  const std::string expected =
      (std::filesystem::path(path).parent_path() / "no_such_case.yaml").string();
  try {
    LoadScenario(path);
    ADD_FAILURE() << "accepted a missing case file";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(expected));
    EXPECT_THAT(e.what(), HasSubstr("no such file"));
  }
  ExpectRejected("horizon_s: 1\n", {"case", "missing"});
}

// A gain CSV of rows x cols zeros with a header line, one entry replaced by `entry`.
std::string GainCsv(int rows, int cols, const std::string& entry = "0") {
  std::string text;
  for (int j = 0; j < cols; ++j) text += (j ? ",x" : "x") + std::to_string(j);
  text += "\n";
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      text += j ? "," : "";
      text += (i == 2 && j == 5) ? entry : "0";
    }
    text += "\n";
  }
  return text;
}

void ExpectGainRejected(const std::string& text, const std::vector<std::string>& parts) {
  const std::string path = Temp("bad_gain.csv", text);
  try {
    LoadGain(path, 16, 3);
    ADD_FAILURE() << "accepted the gain";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    for (const auto& part : parts) EXPECT_THAT(e.what(), HasSubstr(part));
  }
}

TEST(Scenario, GainFileShape) {
  EXPECT_EQ(LoadGain(Temp("k16.csv", GainCsv(16, 64)), 16, 3).rows(), 16);
  EXPECT_EQ(LoadGain(Temp("k19.csv", GainCsv(19, 64)), 16, 3).rows(), 19);
  ExpectGainRejected(GainCsv(16, 63), {"gain is 16x63", "64 columns"});
  ExpectGainRejected(GainCsv(18, 64), {"gain is 18x64", "16 (SG) or 19 (SG+VSC) rows"});
  ExpectGainRejected(GainCsv(64, 16), {"gain is 64x16"});
}

TEST(Scenario, GainFileRejectsNonFiniteEntries) {
  // Data row 3 (file line 4), column 6.
  ExpectGainRejected(GainCsv(19, 64, "nan"), {"line 4, column 6", "finite", "'nan'"});
  ExpectGainRejected(GainCsv(19, 64, "NaN"), {"line 4, column 6", "'NaN'"});
  ExpectGainRejected(GainCsv(19, 64, "inf"), {"line 4, column 6", "'inf'"});
  ExpectGainRejected(GainCsv(19, 64, "1e999"), {"line 4, column 6"});
  ExpectGainRejected(GainCsv(19, 64, "0.1x"), {"line 4, column 6", "'0.1x'"});
  // A "nan" in the first field of the first row is a non-finite number, not a header.
  const std::string path = Temp("nan_first.csv", "nan,0\n0,0\n");
  EXPECT_THROW(ReadMatrixCsv(path), InputError);
}

// ------------------------------------------------------------------ disturbance semantics

TEST(Scenario, ImpulsesFollowTheSeed) {
  const auto load = [](int seed, const std::string& channel) {
    return LoadScenario(
        Temp("impulses.yaml",
             OnIeee68("horizon_s: 1\nseed: " + std::to_string(seed) +
                      "\ndisturbances:\n  - {type: impulse, channel: " + channel +
                      ", generators: all, amplitude: 0.1, random: true, start_s: 0.2}\n")));
  };
  const Scenario a = load(3, "speed"), b = load(3, "speed"), c = load(4, "speed");
  ASSERT_EQ(a.disturbances.kicks.size(), 16u);
  ASSERT_EQ(c.disturbances.kicks.size(), 16u);
  double different = 0.0, sum_sq = 0.0;
  for (int g = 0; g < 16; ++g) {
    EXPECT_EQ(a.disturbances.kicks[g].generator, g);
    EXPECT_DOUBLE_EQ(a.disturbances.kicks[g].start_s, 0.2);
    EXPECT_EQ(a.disturbances.kicks[g].delta_omega_rad_s, b.disturbances.kicks[g].delta_omega_rad_s);
    different = std::max(different, std::abs(a.disturbances.kicks[g].delta_omega_rad_s -
                                             c.disturbances.kicks[g].delta_omega_rad_s));
    sum_sq += std::pow(a.disturbances.kicks[g].delta_omega_rad_s, 2);
  }
  EXPECT_GT(different, 1e-3);
  const double rms = std::sqrt(sum_sq / 16.0);  // ~0.1 (16 draws of N(0, 0.1^2))
  EXPECT_GT(rms, 0.04);
  EXPECT_LT(rms, 0.2);
  // Exciter and mechanical impulses are one step long.
  const Scenario e = load(3, "exciter");
  ASSERT_EQ(e.disturbances.pulses.size(), 16u);
  EXPECT_TRUE(e.disturbances.kicks.empty());
  for (const InputPulse& p : e.disturbances.pulses) {
    EXPECT_EQ(p.channel, InputPulse::Channel::kExciterReference);
    EXPECT_DOUBLE_EQ(p.start_s, 0.2);
    EXPECT_DOUBLE_EQ(p.end_s, 0.2 + e.step_s);
  }
  EXPECT_EQ(load(3, "mechanical").disturbances.pulses[0].channel,
            InputPulse::Channel::kMechanicalPower);
}

TEST(Scenario, OperatingPointScalesVscPower) {
  const Scenario s = LoadScenario(
      Temp("operating_point.yaml",
           OnIeee68("horizon_s: 1\noperating_point: {vsc_power_percent: [50, 0, -50]}\n"
                    "disturbances:\n  - {type: vsc_power, vsc: V1, percent: 20, start_s: 0.1}\n")));
  EXPECT_DOUBLE_EQ(s.grid.vscs[0].p0, 1.5);
  EXPECT_DOUBLE_EQ(s.grid.vscs[1].p0, 1.0);
  EXPECT_DOUBLE_EQ(s.grid.vscs[2].p0, 0.5);
  ASSERT_EQ(s.disturbances.pulses.size(), 1u);
  // The percent of a vsc_power disturbance is of the p0 after the operating point.
  EXPECT_DOUBLE_EQ(s.disturbances.pulses[0].value_pu, 0.3);
  EXPECT_TRUE(std::isinf(s.disturbances.pulses[0].end_s));
}

// ------------------------------------------------------------------ physics

Trajectory RunScenario(const std::string& name, const std::string& body) {
  const Scenario s = LoadScenario(Temp(name, OnIeee68(body)));
  Trajectory traj = Simulate(s);
  EXPECT_TRUE(traj.failure.empty()) << traj.failure;
  EXPECT_EQ(traj.steps.size(), static_cast<std::size_t>(std::lround(s.horizon_s / s.step_s)) + 1);
  return traj;
}

const PlantOutputs& At(const Trajectory& traj, double t) {
  return traj.steps.at(static_cast<std::size_t>(std::lround(t / 0.01)));
}

double Omega(const PlantOutputs& o, int g) { return o.wadc_state(4 * g + 1); }

double MaxMotion(const Trajectory& traj, double t0, double t1) {
  double m = 0.0;
  for (const PlantOutputs& o : traj.steps) {
    if (o.time_s < t0 - 1e-9 || o.time_s > t1 + 1e-9) continue;
    m = std::max(m, (o.state - traj.steps.front().state).cwiseAbs().maxCoeff());
  }
  return m;
}

TEST(ScenarioPhysics, NoDisturbanceStaysAtEquilibrium) {
  const Trajectory traj = RunScenario("quiet.yaml", "horizon_s: 1\n");
  EXPECT_LE(MaxMotion(traj, 0.0, 1.0), 1e-8);
  // Also at a changed operating point: the power flow is solved with the new VSC powers.
  const Trajectory moved = RunScenario(
      "quiet_op.yaml", "horizon_s: 1\noperating_point: {vsc_power_percent: [50, 0, -50]}\n");
  EXPECT_LE(MaxMotion(moved, 0.0, 1.0), 1e-8);
}

TEST(ScenarioPhysics, MechanicalPowerStepAcceleratesThatGenerator) {
  // G5 (H = 26 s on 100 MVA): d omega/dt = omega0 / (2 H) dP at first, the electrical
  // response building up only as its angle moves.
  constexpr int kG5 = 4;
  constexpr double kDp = 0.5;
  const double expected_rate = 2.0 * M_PI * 60.0 / (2.0 * 26.0) * kDp;
  for (double sign : {1.0, -1.0}) {
    SCOPED_TRACE(sign);
    const Trajectory traj = RunScenario(
        "mechanical_step.yaml",
        "horizon_s: 0.3\ndisturbances:\n  - {type: mechanical_power, generator: G5, delta_pu: " +
            std::to_string(sign * kDp) + ", start_s: 0.1}\n");
    EXPECT_LE(std::abs(Omega(At(traj, 0.1), kG5)), 1e-9);  // nothing before start_s
    const PlantOutputs& o = At(traj, 0.15);
    EXPECT_NEAR(Omega(o, kG5), sign * expected_rate * 0.05, 0.25 * expected_rate * 0.05);
    for (int g = 0; g < 16; ++g) {
      if (g == kG5) continue;
      EXPECT_LT(std::abs(Omega(o, g)), 0.5 * std::abs(Omega(o, kG5))) << g;
    }
    EXPECT_GT(sign * Omega(At(traj, 0.3), kG5), 0.0);
  }
}

TEST(ScenarioPhysics, LoadStepLowersFrequencyAndLoadSheddingRaisesIt) {
  for (double sign : {1.0, -1.0}) {
    SCOPED_TRACE(sign);
    const Trajectory traj =
        RunScenario("load_step.yaml",
                    "horizon_s: 0.8\ndisturbances:\n  - {type: load_step, bus: 21, delta_p: " +
                        std::to_string(sign * 1.0) + ", start_s: 0.1}\n");
    EXPECT_NEAR(At(traj, 0.09).bus_frequency_hz.mean(), 60.0, 1e-8);
    // No governors, D = 0: the mean frequency moves ~omega0 dP / (2 sum H) = 0.015 Hz/s.
    for (double t : {0.3, 0.5, 0.8}) {
      const double df = At(traj, t).bus_frequency_hz.mean() - 60.0;
      EXPECT_LT(sign * df, -1e-3) << "t = " << t;
    }
  }
}

TEST(ScenarioPhysics, LineOutageMovesTheSystem) {
  const Trajectory traj =
      RunScenario("line_outage.yaml",
                  "horizon_s: 1\ndisturbances:\n  - {type: line_outage, start_s: 0.2, "
                  "branches: [{from: 61, to: 36, circuit: 1}, {from: 53, to: 47}]}\n");
  EXPECT_LE(MaxMotion(traj, 0.0, 0.2), 1e-8);
  EXPECT_GT(MaxMotion(traj, 0.2, 1.0), 1e-6);
  EXPECT_GT(MaxMotion(traj, 0.2, 1.0), 1e-3);  // a real swing, not round-off
  // Reclosed after 0.1 s: a smaller excursion than the permanent outage.
  const Trajectory reclosed = RunScenario(
      "line_reclosed.yaml",
      "horizon_s: 1\ndisturbances:\n  - {type: line_outage, start_s: 0.2, duration_s: 0.1, "
      "branches: [{from: 61, to: 36, circuit: 1}, {from: 53, to: 47}]}\n");
  EXPECT_GT(MaxMotion(reclosed, 0.2, 1.0), 1e-6);
  EXPECT_LT(MaxMotion(reclosed, 0.2, 1.0), MaxMotion(traj, 0.2, 1.0));
}

TEST(ScenarioPhysics, FaultDepressesVoltagesUntilCleared) {
  // A bolted fault at bus 29 next to G9 (bus 9), 0.1-0.15 s, cleared without a trip.
  const Trajectory traj =
      RunScenario("fault.yaml",
                  "horizon_s: 0.6\ndisturbances:\n  - {type: fault, bus: 29, start_s: 0.1, "
                  "clear_s: 0.15, reactance_pu: 0.0001}\n");
  constexpr int kG9 = 8;
  const Eigen::VectorXd v0 = At(traj, 0.09).terminal_voltage;
  EXPECT_NEAR(v0(kG9), 1.025, 1e-6);  // the power-flow set point
  for (double t : {0.11, 0.13, 0.14}) {
    const Eigen::VectorXd v = At(traj, t).terminal_voltage;
    EXPECT_LT(v(kG9), 0.5 * v0(kG9)) << "t = " << t;
    EXPECT_LT(v.mean(), 0.97 * v0.mean()) << "t = " << t;
  }
  for (double t : {0.3, 0.6}) {
    const Eigen::VectorXd v = At(traj, t).terminal_voltage;
    EXPECT_GT(v.minCoeff() / v0.minCoeff(), 0.9) << "t = " << t;
    EXPECT_GT((v.array() / v0.array()).minCoeff(), 0.9) << "t = " << t;
  }
  // Tripping 28-29 at clearing leaves a different network: the runs part after 0.15 s.
  const Trajectory tripped =
      RunScenario("fault_trip.yaml",
                  "horizon_s: 0.6\ndisturbances:\n  - {type: fault, bus: 29, start_s: 0.1, "
                  "clear_s: 0.15, reactance_pu: 0.0001, trip: [{from: 28, to: 29}]}\n");
  EXPECT_LE((At(tripped, 0.15).state - At(traj, 0.15).state).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT((At(tripped, 0.6).state - At(traj, 0.6).state).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(ScenarioPhysics, SpeedImpulseSetsOmega) {
  constexpr double kA = 0.1;  // rad/s electrical
  const Trajectory traj =
      RunScenario("speed_impulse.yaml",
                  "horizon_s: 0.2\nplant: {model: 4th}\ndisturbances:\n  - {type: impulse, "
                  "channel: speed, generators: [G1], amplitude: 0.1}\n");
  EXPECT_LE(std::abs(Omega(traj.steps[0], 0)), 1e-12);  // the row at t = 0 is before the kick
  const PlantOutputs& first = traj.steps[1];
  EXPECT_LT(std::abs(Omega(first, 0) - kA), 0.2 * kA);
  for (int g = 1; g < 16; ++g) EXPECT_LT(std::abs(Omega(first, g)), 0.2 * kA) << g;
  // The angle integrates the speed: about kA * dt after the first step.
  EXPECT_NEAR(first.wadc_state(0), kA * 0.01, 0.2 * kA * 0.01);
}

TEST(ScenarioPhysics, ExciterImpulseKicksTheFieldVoltage) {
  // One step (dt = 0.01 s) of dV = a on G3's first-order exciter (K_a = 20, T_a = 0.05 s):
  // E_fd rises by about K_a (1 - exp(-dt / T_a)) a = 3.6 a.
  constexpr double kA = 0.05;
  const Trajectory traj =
      RunScenario("exciter_impulse.yaml",
                  "horizon_s: 0.1\nplant: {model: 4th}\ndisturbances:\n  - {type: impulse, "
                  "channel: exciter, generators: [G3], amplitude: 0.05, start_s: 0.02}\n");
  constexpr int kG3 = 2;
  const double expected = 20.0 * (1.0 - std::exp(-0.01 / 0.05)) * kA;
  EXPECT_LT(std::abs(At(traj, 0.02).wadc_state(4 * kG3 + 3)), 1e-9);
  EXPECT_NEAR(At(traj, 0.03).wadc_state(4 * kG3 + 3), expected, 0.2 * expected);
  // Afterwards E_fd decays back towards its operating value at rate 1 / T_a.
  EXPECT_LT(At(traj, 0.08).wadc_state(4 * kG3 + 3), 0.5 * expected);
}

TEST(ScenarioPhysics, VscPowerStepChangesDeliveredPower) {
  const Trajectory traj =
      RunScenario("vsc_step.yaml",
                  "horizon_s: 0.5\noperating_point: {vsc_power_percent: [50, 0, -50]}\n"
                  "disturbances:\n  - {type: vsc_power, vsc: V1, percent: 20, start_s: 0.1}\n");
  EXPECT_NEAR(At(traj, 0.09).vsc_power(0).real(), 1.5, 1e-9);
  EXPECT_NEAR(At(traj, 0.09).vsc_power(2).real(), 0.5, 1e-9);
  EXPECT_LE(MaxMotion(traj, 0.0, 0.1), 1e-8);
  EXPECT_NEAR(At(traj, 0.11).vsc_power(0).real(), 1.8, 1e-9);
  EXPECT_NEAR(At(traj, 0.5).vsc_power(0).real(), 1.8, 1e-9);
  // More injection, no governors: the mean frequency rises.
  EXPECT_GT(At(traj, 0.5).bus_frequency_hz.mean(), 60.0 + 1e-4);
}

TEST(ScenarioPhysics, VscReactivePowerRaisesTheVoltageNearby) {
  const Trajectory traj =
      RunScenario("vsc_q.yaml",
                  "horizon_s: 0.3\ndisturbances:\n"
                  "  - {type: vsc_reactive_power, vsc: V2, delta_pu: 0.5, start_s: 0.1}\n");
  EXPECT_NEAR(At(traj, 0.09).vsc_power(1).imag(), 0.0, 1e-9);
  EXPECT_NEAR(At(traj, 0.11).vsc_power(1).imag(), 0.5, 1e-9);
  // V2 sits at bus 42 next to G15 (bus 15): its terminal voltage rises at once.
  EXPECT_GT(At(traj, 0.11).terminal_voltage(14), At(traj, 0.09).terminal_voltage(14) + 1e-4);
}

// The nonlinear plant through the WAMS channel: an ideal channel is the direct feedback;
// delays change the trajectory.
TEST(ScenarioPhysics, ChannelFeedsTheSameControlLaw) {
  const std::string gain = "gain: " + test::SourcePath("scenarios/gains/lqr-reference.csv") +
                           "\nhorizon_s: 1\ndisturbances:\n"
                           "  - {type: impulse, channel: exciter, generators: all, amplitude: 0.1,"
                           " random: true}\n";
  const Trajectory direct = RunScenario("direct.yaml", gain);
  const Trajectory ideal = RunScenario("ideal.yaml", gain + "channel: {max_delay_s: 0, loss: 0}\n");
  const Trajectory delayed =
      RunScenario("delayed.yaml", gain + "channel: {max_delay_s: 0.1, loss: 0.05, seed: 4}\n");
  ASSERT_EQ(direct.steps.size(), ideal.steps.size());
  ASSERT_EQ(direct.steps.size(), delayed.steps.size());
  double ideal_gap = 0.0, delayed_gap = 0.0;
  for (std::size_t t = 0; t < direct.steps.size(); ++t) {
    ideal_gap =
        std::max(ideal_gap, (ideal.steps[t].state - direct.steps[t].state).cwiseAbs().maxCoeff());
    delayed_gap = std::max(delayed_gap,
                           (delayed.steps[t].state - direct.steps[t].state).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(ideal_gap, 1e-12);
  EXPECT_GT(delayed_gap, 1e-5);
}

// A disturbance active at t = 0 must act on the power-flow operating point, exactly like
// the same disturbance one step later acts one step later.
void ExpectTimeShiftInvariant(const std::string& disturbance) {
  SCOPED_TRACE(disturbance);
  const Trajectory at0 =
      RunScenario("at0.yaml", "horizon_s: 0.5\nplant: {model: 4th}\ndisturbances:\n  - " +
                                  disturbance + ", start_s: 0}\n");
  const Trajectory at1 =
      RunScenario("at1.yaml", "horizon_s: 0.51\nplant: {model: 4th}\ndisturbances:\n  - " +
                                  disturbance + ", start_s: 0.01}\n");
  EXPECT_LE(at0.steps[0].wadc_state.cwiseAbs().maxCoeff(), 1e-9);
  for (std::size_t k = 0; k < at0.steps.size(); k += 10) {
    EXPECT_LE((at0.steps[k].wadc_state - at1.steps[k + 1].wadc_state).cwiseAbs().maxCoeff(), 1e-5)
        << "t = " << at0.steps[k].time_s;
  }
}

TEST(ScenarioPhysics, InputPulseAtTimeZeroStartsFromTheOperatingPoint) {
  ExpectTimeShiftInvariant("{type: impulse, channel: exciter, generators: [G1], amplitude: 0.1");
  ExpectTimeShiftInvariant("{type: mechanical_power, generator: G5, delta_pu: 0.5");
}

// A network event at t = 0 disturbs the operating point; it is not absorbed into it.
TEST(ScenarioPhysics, NetworkEventAtTimeZeroStartsFromTheOperatingPoint) {
  ExpectTimeShiftInvariant("{type: line_outage, branches: [{from: 61, to: 36, circuit: 1}]");
  ExpectTimeShiftInvariant("{type: load_step, bus: 21, delta_p: 1");
}

}  // namespace
}  // namespace wadc
