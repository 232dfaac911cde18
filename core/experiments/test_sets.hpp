// The test sets of the paper's Section V: seeded draws of scenarios, each written as an
// ordinary scenario file (docs/scenario-format.md) that `wadc simulate` reruns.
//
//   delay:           a time-invariant delay per SG link h_i ~ U[0, h_max];
//   operating point: each VSC's injection p0 (1 + e_v / 100), e_v ~ U[-level, level] %, and
//                    1 to 3 lines out that keep the grid one island, the power flow re-solved;
//                    the links' delays as the delay set at h_max;
//   packet loss:     the delays at h_max and each PMU packet lost with probability p
//                    (per link and step, or the paper's slot model: one draw per step).
// Every scenario has its own input disturbance, the training's: a one-step impulse of
// N(0, a^2) pu on every SG's exciter reference (a = 1 pu).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/io/case.hpp"
#include "core/control_step.hpp"

namespace wadc {

struct TestSetSpec {
  enum class Kind { kDelay, kOperatingPoint, kPacketLoss };
  std::string name;  // "delay-0.10": the set's folder
  Kind kind = Kind::kDelay;
  double max_delay_s = 0.1;
  double vsc_perturbation_percent = 0.0;  // operating point
  double loss_probability = 0.0;          // packet loss
  bool slot_losses = false;
  int count = 100;
  std::uint64_t seed = 1;
  double horizon_s = 20.0;
  double step_s = kControlStepS;
  double impulse_amplitude_pu = 1.0;
};

struct TestScenario {
  std::string name;                      // "s017"
  int seed = 0;                          // of the impulse amplitudes and the losses
  std::vector<double> delays_s;          // per SG, on the step grid
  std::vector<double> vsc_power_percent; // empty: the case's operating point
  std::vector<Branch> branches_out;
};

struct TestSet {
  TestSetSpec spec;
  std::vector<TestScenario> scenarios;
  int islanding_redraws = 0;              // outage draws that split the grid, drawn again
  std::vector<std::string> not_converged; // operating points whose power flow failed: excluded
};

// The set's draws from spec.seed alone: the same spec gives the same set.
TestSet GenerateTestSet(const Case& grid, const TestSetSpec& spec);

// The scenario file of one test scenario (its case at `case_path`, as the file will name it).
std::string TestScenarioYaml(const TestSetSpec& spec, const TestScenario& scenario,
                             const std::string& case_path);

// Writes dir/<name>.yaml per scenario and dir/index.csv (one row per scenario, plus the
// excluded ones with the reason), each file under a temporary name first.
void WriteTestSet(const TestSet& set, const std::string& case_file, const std::string& dir);

}  // namespace wadc
