#include "core/control/wams_attack.hpp"

#include <algorithm>

namespace wadc {

long WamsAttack::LagSteps() const {
  if (kind == Kind::kReplay) return steps;
  if (kind == Kind::kTimestamp) return std::max(0L, steps);
  return 0;
}

SampleChecks::Verdict SampleChecks::Check(const Eigen::Vector4d& sample,
                                          const Eigen::Vector4d& held,
                                          long steps_since_held) const {
  if ((sample.array().abs() > max_abs.array()).any()) return Verdict::kOutOfBounds;
  const double steps = static_cast<double>(std::max(1L, steps_since_held));
  if (((sample - held).array().abs() > steps * max_change_per_step.array()).any())
    return Verdict::kTooFast;
  return Verdict::kGood;
}

}  // namespace wadc
