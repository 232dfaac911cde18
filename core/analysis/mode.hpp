// An oscillation mode: a continuous-time eigenvalue with its frequency and damping ratio, and
// what its source tells of it beyond that: a model's participation factors and swing groups
// (core/analysis/small_signal), or the energy it puts into measured signals
// (core/analysis/mode_estimate).
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace wadc {

// Frequency (Hz) and damping ratio -Re / |lambda| of a continuous eigenvalue (a zero one is
// undamped).
inline double FrequencyHz(std::complex<double> lambda) {
  return lambda.imag() / (2.0 * std::numbers::pi);
}
inline double DampingRatio(std::complex<double> lambda) {
  const double mag = std::abs(lambda);
  return mag > 0.0 ? -lambda.real() / mag : 0.0;
}

struct Mode {
  std::complex<double> eigenvalue;  // continuous time, 1/s
  double freq_hz = 0.0;
  double damping = 0.0;  // -Re / |lambda|
  // Of a model's mode (AnalyzeModes; empty for one seen in signals): the generators' sums of
  // participation factors, total 1, and those taking part (participation >= 10 % of the
  // largest) split by the phase of their speed in the right eigenvector: group_a swings
  // against group_b.
  Eigen::VectorXd generator_participation;
  std::vector<int> group_a, group_b;
  // Of a mode seen in signals (EstimateModes; 0 for a model's): the sum over the signals of
  // |amplitude|^2 over the window.
  double energy = 0.0;
};

// The mode of a continuous eigenvalue, its frequency and damping filled in.
inline Mode ModeOf(std::complex<double> lambda) {
  Mode m;
  m.eigenvalue = lambda;
  m.freq_hz = FrequencyHz(lambda);
  m.damping = DampingRatio(lambda);
  return m;
}

}  // namespace wadc
