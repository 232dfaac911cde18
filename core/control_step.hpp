// The paper's sensing and control step: PMU samples, WAMS delays in whole steps, the design
// model's discretization and the plant's control steps use it unless a scenario says
// otherwise.
#pragma once

namespace wadc {

inline constexpr double kControlStepS = 0.01;

}  // namespace wadc
