#include "core/experiments/swing_measures.hpp"

#include <cmath>
#include <limits>

namespace wadc {

double SwingPeak(const Eigen::VectorXd& time_s, const Eigen::VectorXd& deviation, double from_s) {
  double peak = std::numeric_limits<double>::quiet_NaN();
  for (Eigen::Index t = 0; t < deviation.size(); ++t) {
    if (time_s(t) < from_s) continue;
    const double size = std::abs(deviation(t));
    peak = std::isnan(peak) ? size : std::max(peak, size);
  }
  return peak;
}

double SettlingTime(const Eigen::VectorXd& time_s, const Eigen::VectorXd& deviation, double band) {
  Eigen::Index t = deviation.size();
  while (t > 0 && std::abs(deviation(t - 1)) <= band) --t;
  if (t == deviation.size()) return std::numeric_limits<double>::infinity();
  return time_s(t);
}

}  // namespace wadc
