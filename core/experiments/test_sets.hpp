// The test sets of the paper's Section V: seeded draws of scenarios, each written as an
// ordinary scenario file (docs/scenario-format.md) that `wadc simulate` reruns.
//
//   delay:           a time-invariant delay per SG link h_i = u_i h_max, u_i ~ U[0, 1),
//                    rounded to whole steps;
//   operating point: each VSC's injection p0 (1 + e_v / 100), e_v = level (2 w_v - 1) with
//                    w_v ~ U[0, 1), and 1 to 3 lines out that keep the grid one island, the
//                    power flow re-solved; the links' delays as the delay set at h_max;
//   packet loss:     the delays at h_max and each PMU packet lost with probability p
//                    (per link and step, or the paper's slot model: one draw per step).
// Every scenario has its own input disturbance, the training's: a one-step impulse of
// N(0, a^2) pu on every SG's exciter reference (a = 1 pu).
//
// Common random numbers: scenario n's draws come from (spec.seed, n) alone and in a fixed
// order (u_i per link, then w_v and the outages), and a level scales them only after the
// draw. So sets of one study given the same seed (as `wadc reproduce` gives every set) are
// paired: scenario n of every level has the same disturbance and channel seed, hence the
// same impulse amplitudes and, per link and step, the same uniform number that PacketLost
// thresholds by p (a packet lost at p is lost at any p' > p); the same u_i, its delay u_i
// h_max; the same w_v and lines out. Level differences are then paired differences.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/control_step.hpp"
#include "core/io/case.hpp"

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
  std::string name;                       // "s017"
  int seed = 0;                           // of the impulse amplitudes and the losses
  std::vector<double> delay_fractions;    // u_i per SG in [0, 1): the delay is u_i h_max
  std::vector<double> delays_s;           // per SG, u_i h_max on the step grid
  std::vector<double> vsc_power_percent;  // empty: the case's operating point
  std::vector<Branch> branches_out;
};

struct TestSet {
  TestSetSpec spec;
  std::vector<TestScenario> scenarios;
  int islanding_redraws = 0;               // outage draws that split the grid, drawn again
  std::vector<std::string> not_converged;  // operating points whose power flow failed: excluded
};

// The set's draws from spec.seed alone: the same spec gives the same set, and specs that
// differ only in their level (h_max, the perturbation, p) give paired sets.
TestSet GenerateTestSet(const Case& grid, const TestSetSpec& spec);

// The scenario file of one test scenario (its case at `case_path`, as the file will name it).
std::string TestScenarioYaml(const TestSetSpec& spec, const TestScenario& scenario,
                             const std::string& case_path);

// Writes dir/<name>.yaml per scenario and dir/index.csv (one row per scenario: its seed, the
// u_i of its links in delay_u, its delays and operating point; plus the excluded ones with
// the reason), each file under a temporary name first.
void WriteTestSet(const TestSet& set, const std::string& case_file, const std::string& dir);

}  // namespace wadc
