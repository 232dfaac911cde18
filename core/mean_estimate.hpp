// A mean with the standard error of the mean, for reports of sampled quantities.
#pragma once

#include <cmath>
#include <vector>

namespace wadc {

struct Estimate {
  double mean = 0.0, standard_error = 0.0;
};

inline Estimate MeanOf(const std::vector<double>& v) {
  Estimate e;
  for (double x : v) e.mean += x / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - e.mean) * (x - e.mean);
  e.standard_error =
      v.size() > 1 ? std::sqrt(ss / (v.size() - 1.0) / static_cast<double>(v.size())) : 0.0;
  return e;
}

}  // namespace wadc
