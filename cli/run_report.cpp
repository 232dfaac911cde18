#include "cli/run_report.hpp"

namespace wadc::cli {

nlohmann::json MetricsJson(const TrajectoryMetrics& m) {
  return {{"r0", m.r0()},
          {"state_cost", m.state_cost},
          {"input_cost", m.input_cost},
          {"msfd_hz2", m.msfd_hz2},
          {"max_frequency_deviation_hz", m.max_frequency_deviation_hz}};
}

}  // namespace wadc::cli
