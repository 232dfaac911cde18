// The delay margin of a WADC gain on the 6th-order plant: the largest fixed, equal delay on
// every WAMS link (whole steps) that a run keeps stable, by bisection over the runs of
// scenarios that differ only in that delay. Each run: the gain, every link h steps late, one
// random speed impulse of 0.1 rad/s standard deviation on every SG at 1 s, 30 s. Two tests
// of the same runs:
//   envelope: the run keeps synchronism and the largest generator-bus frequency deviation
//             of the last 5 s is below that of the first 5 s after the impulse;
//   decay:    envelope, and the last 5 s's deviation also below the 5 s before them (the
//             oscillation still shrinks at the end). The first 5 s hold the impulse's own
//             kick, so a slowly growing oscillation passes the envelope test for a few steps
//             of delay past the onset of growth; it fails the decay test.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/analysis/delay_margin.hpp"
#include "core/analysis/linear_model.hpp"
#include "core/control_step.hpp"

namespace wadc {

// The delay system of gain k (a row per control node: the SGs, then any VSCs) on the
// design model: each SG row reads its own SG undelayed, everything else through the links.
DelaySystem GainDelaySystem(const LinearizedCase& design_model, const Eigen::MatrixXd& k);

// The largest |f - f(0)| over the generator buses in three windows of a run, Hz (NaN for a
// window the run did not reach).
struct FrequencyEnvelopes {
  double first_hz = 0.0;     // the first 5 s after the impulse
  double previous_hz = 0.0;  // the 5 s before the last 5 s
  double last_hz = 0.0;      // the last 5 s
};

struct PlantProbe {
  int h = 0;
  bool completed = false;  // reached the horizon (kept synchronism, no solver failure)
  std::string failure;     // why not
  FrequencyEnvelopes envelopes;
  bool envelope() const { return completed && envelopes.last_hz < envelopes.first_hz; }
  bool decay() const { return envelope() && envelopes.last_hz < envelopes.previous_hz; }
};

struct PlantDelayMargins {
  DelayMargin envelope;
  DelayMargin decay;
  std::vector<PlantProbe> probes;  // by h, shared by both searches
};

// The scenario file of the run at delay h (paths absolute, so that `wadc simulate` reruns
// it from anywhere).
std::string PlantProbeScenarioYaml(const std::string& case_path, const std::string& gain_path,
                                   int h, int num_generators);

// Both margins over h in [0, max_steps]; each probe's scenario is written to
// work_dir/h<h>.yaml, and each new probe goes to `progress`.
PlantDelayMargins PlantMargins(const std::string& case_path, const std::string& gain_path,
                               int max_steps, const std::string& work_dir,
                               const std::function<void(const PlantProbe&)>& progress = {});

}  // namespace wadc
