// What a sweep and its scenario workers put on the wire (scenario_worker/run_wire.hpp): the
// design a worker rebuilds is the sweep's, the measures come back bit for bit, NaN included,
// and the scenario a worker runs, with its case elsewhere, is the sweep's file's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/control/structured_gain.hpp"
#include "core/simulation/scenario.hpp"
#include "scenario_worker/run_wire.hpp"
#include "tests/test_paths.hpp"

namespace wadc::scenario_worker {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(RunWire, TheWorkersDesignIsTheSweeps) {
  const DesignUnderTest dc{"DC-15", "vsc.csv",
                           LoadGain(test::SourcePath("scenarios/gains/vsc.csv"), 16, 3),
                           DelayCompensatorSpec{0.15, 15}};
  const SweepRun run{"delay-0.10/s000 DC-15", "s000.yaml", &dc};
  msg::ScenarioRunRequest m = RequestOf(run, "scenario text", 3, 100.0, 2);
  const DesignUnderTest back = DesignOf(m);
  EXPECT_EQ(back.name, "DC-15");
  EXPECT_EQ(back.gain_file, "vsc.csv");
  ASSERT_EQ(back.gain.rows(), dc.gain.rows());
  ASSERT_EQ(back.gain.cols(), dc.gain.cols());
  EXPECT_TRUE((back.gain.array() == dc.gain.array()).all());
  ASSERT_TRUE(back.compensator.has_value());
  EXPECT_EQ(back.compensator->max_relative_error, 0.15);
  EXPECT_EQ(back.compensator->seed, 15u);
  EXPECT_EQ(m.r(), 100.0);
  EXPECT_EQ(m.watched_generator(), 2);
  EXPECT_EQ(m.case_id(), 3u);  // the case by its number, its text sent once per sweep

  const DesignUnderTest none{"no-WADC", "", Eigen::MatrixXd(), std::nullopt};
  const DesignUnderTest none_back = DesignOf(RequestOf({"x", "s.yaml", &none}, "", 0, 1.0, 2));
  EXPECT_EQ(none_back.gain.rows(), 0);
  EXPECT_FALSE(none_back.compensator.has_value());

  m.gain_rows(7);  // 19 x 64 entries do not make rows of 7
  EXPECT_THROW(DesignOf(m), InputError);
}

TEST(RunWire, MeasuresComeBackBitForBit) {
  RunMeasures m;
  m.completed = false;
  m.lost_synchronism = true;
  m.reached_s = 12.34;
  m.state_cost = 0.1 + 0.2;  // not a short decimal
  m.input_cost = std::nextafter(1.0, 2.0);
  m.msfd_coi_hz2 = 1e-300;
  m.msfd_bus_hz2 = 3.0;
  m.peak_coi_hz = 4.0;
  m.peak_bus_hz = 5.0;
  m.swing_peak_bus_hz = 4.5;
  m.settling_bus_s = std::numeric_limits<double>::infinity();  // never settled
  m.seen_freq_hz = std::numeric_limits<double>::quiet_NaN();   // no mode seen
  m.seen_damping = -0.0;
  m.wall_s = 0.25;
  const RunMeasures back = MeasuresOf(ResultOf(msg::ScenarioRunRequest{}, "worker-1", m));
  EXPECT_EQ(back.completed, m.completed);
  EXPECT_EQ(back.lost_synchronism, m.lost_synchronism);
  for (auto [ours, theirs] : {std::pair{back.reached_s, m.reached_s},
                              {back.state_cost, m.state_cost},
                              {back.input_cost, m.input_cost},
                              {back.msfd_coi_hz2, m.msfd_coi_hz2},
                              {back.msfd_bus_hz2, m.msfd_bus_hz2},
                              {back.peak_coi_hz, m.peak_coi_hz},
                              {back.peak_bus_hz, m.peak_bus_hz},
                              {back.swing_peak_bus_hz, m.swing_peak_bus_hz},
                              {back.settling_bus_s, m.settling_bus_s},
                              {back.seen_freq_hz, m.seen_freq_hz},
                              {back.seen_damping, m.seen_damping},
                              {back.wall_s, m.wall_s}}) {
    EXPECT_TRUE(SameBits(ours, theirs)) << ours << " vs " << theirs;
  }
}

TEST(RunWire, TheScenarioWithItsCaseElsewhereIsTheSame) {
  const auto dir = std::filesystem::temp_directory_path() / "wadc_tests" / "RunWire.case";
  std::filesystem::remove_all(dir / "copy");
  std::filesystem::create_directories(dir / "set");
  const std::string file = (dir / "set" / "s0.yaml").string();
  const std::string relative = std::filesystem::relative(test::Ieee68(), dir / "set").string();
  std::ofstream(file)
      << "# a comment\ncase: " << relative << "\nplant: {model: 6th, exciters: paper}\n"
      << "horizon_s: 0.2\nseed: 7\nchannel:\n  delays_s: [0.05, 0.05, 0.07, 0.07, 0.01, 0.06, "
         "0.09, 0.08, "
      << "0.05, 0.09, 0.02, 0.03, 0.09, 0.01, 0.09, 0.07]\n  loss: 0.025\n"
      << "disturbances:\n  - {type: impulse, channel: exciter, generators: all, amplitude: 1, "
      << "random: true, start_s: 0}\n";
  EXPECT_EQ(std::filesystem::canonical(CaseFileOf(file)),
            std::filesystem::canonical(test::Ieee68()));
  std::filesystem::create_directories(dir / "copy");
  const std::string copy = (dir / "copy" / "case.yaml").string();
  std::filesystem::copy_file(test::Ieee68(), copy);
  const std::string moved = (dir / "copy" / "scenario.yaml").string();
  std::ofstream(moved) << WithCase(ReadText(file), copy);
  const Scenario a = LoadScenario(file), b = LoadScenario(moved);
  EXPECT_EQ(b.case_file, copy);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(ScenarioLinks(a).delay_steps, ScenarioLinks(b).delay_steps);
  EXPECT_EQ(ScenarioLinks(a).loss_probability, ScenarioLinks(b).loss_probability);
  EXPECT_EQ(a.horizon_s, b.horizon_s);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wadc::scenario_worker
