// The size and the end of a frequency swing, per run: what the paper's "maximum frequency
// deviation" and "time to reach steady state" (Fig. 4) compare, measured after the
// disturbance's own first samples (an exciter impulse moves a bus frequency at its first
// sample by the same amount whatever the design) and against a stated band.
#pragma once

#include <Eigen/Dense>

namespace wadc {

// From here on a deviation counts as the swing (s after the disturbance's start).
inline constexpr double kSwingFromS = 0.1;
// Settled: |deviation| within this fraction of the run's own swing peak.
inline constexpr double kSettlingBandOfPeak = 0.02;

// max |deviation| over the samples at or after from_s; NaN when none is that late.
double SwingPeak(const Eigen::VectorXd& time_s, const Eigen::VectorXd& deviation,
                 double from_s = kSwingFromS);

// The first sample time from which |deviation| stays within `band` to the end; +inf when
// the last sample is outside it.
double SettlingTime(const Eigen::VectorXd& time_s, const Eigen::VectorXd& deviation, double band);

}  // namespace wadc
