// The oscillation modes seen in measured signals: multi-signal Prony analysis (linear
// prediction with one characteristic polynomial shared by every signal, its roots the
// discrete poles, then each signal's complex amplitudes by least squares). What a
// ring-down of the generator-bus frequencies shows of the inter-area modes, with no model.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "core/analysis/mode.hpp"

namespace wadc {

// Poles damped more than this are the fit's spare poles, not oscillations.
inline constexpr double kMaxOscillationDamping = 0.5;

// `signals`: one column per signal, rows every dt_s. Fits `order` poles (oscillatory modes
// take two) and the value each signal settles at, and returns the oscillations (imag > 0,
// damping below kMaxOscillationDamping) with freq_hz in [min_hz, max_hz], the most
// energetic first (energy: what the mode puts into the signals over the window). Throws
// std::invalid_argument when there are fewer than 3 * order samples.
std::vector<Mode> EstimateModes(const Eigen::MatrixXd& signals, double dt_s, int order,
                                double min_hz, double max_hz);

}  // namespace wadc
