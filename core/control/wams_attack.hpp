// Cyber perturbations of the WAMS (a scenario's `attacks`), applied where the network is:
// at each receiver's model of its links (NodeChannel), the same code in one process and
// over DDS. And what a receiver checks of a sample before it takes it (`sample_checks`):
// a sample that fails is marked bad and the last good one is held, as for a lost packet.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <vector>

namespace wadc {

// One attack on the PMU stream of one SG, over the samples sent in steps [first_step,
// last_step]. Its SG's own control node, which measures it locally, is never attacked.
struct WamsAttack {
  enum class Kind {
    kBias,       // false data: `amount` (4 states) added to each sample
    kRamp,       // false data: `amount` per step added, growing from the first step
    kReplay,     // false data: the sample of `steps` earlier sent again as the current one
    kDenial,     // denial of service: every sample lost
    kTimestamp,  // each sample's time stamp moved by `steps`: > 0 an older state passed for
                 // the current one; < 0 the current one looks `steps` old (and is refused
                 // as stale: it never is the sample a step expects)
  };
  Kind kind = Kind::kBias;
  int generator = 0;
  long first_step = 0;
  long last_step = 0;
  Eigen::Vector4d amount = Eigen::Vector4d::Zero();
  long steps = 0;

  bool Touches(int g, long sent) const {
    return g == generator && sent >= first_step && sent <= last_step;
  }
  // How many steps back the true state of a sample sent at `sent` is (replay, timestamp > 0).
  long LagSteps() const;
};

// The checks a control node makes of each remote sample before it holds it (besides a
// non-finite state, always refused): each state's deviation within max_abs, its change
// from the sample held within max_change_per_step for each step between them, and its age
// within wait_steps (a phasor data concentrator's wait time, past which a sample is stale):
// in steps, the step that would take it less the step it was sampled at.
struct SampleChecks {
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  static constexpr long kNoWait = std::numeric_limits<long>::max();
  Eigen::Vector4d max_abs = Eigen::Vector4d::Constant(kNone);
  Eigen::Vector4d max_change_per_step = Eigen::Vector4d::Constant(kNone);
  long wait_steps = kNoWait;

  bool Late(long age_steps) const { return age_steps > wait_steps; }
  // By a receiver's own clock (realtime): a sample `age_s` old on arrival, against the wait
  // time in its whole steps.
  bool LateOnArrival(double age_s, double step_s) const {
    return wait_steps != kNoWait && age_s > static_cast<double>(wait_steps) * step_s;
  }

  enum class Verdict { kGood, kOutOfBounds, kTooFast };
  Verdict Check(const Eigen::Vector4d& sample, const Eigen::Vector4d& held,
                long steps_since_held) const;
};

// What a receiver counts per link: samples the attacks altered or withheld, samples its
// checks refused.
struct LinkTampering {
  long attacked = 0;
  long out_of_bounds = 0;
  long too_fast = 0;
  long stale = 0;

  LinkTampering& operator+=(const LinkTampering& o) {
    attacked += o.attacked;
    out_of_bounds += o.out_of_bounds;
    too_fast += o.too_fast;
    stale += o.stale;
    return *this;
  }
};

}  // namespace wadc
