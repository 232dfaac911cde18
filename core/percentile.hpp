// The p-quantile of samples (nearest rank below), for reports of latencies and ages.
#pragma once

#include <algorithm>
#include <vector>

namespace wadc {

inline double Percentile(std::vector<double> samples, double p) {
  if (samples.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(samples.size() - 1));
  std::nth_element(samples.begin(), samples.begin() + static_cast<long>(k), samples.end());
  return samples[k];
}

}  // namespace wadc
