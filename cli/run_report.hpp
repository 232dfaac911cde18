// The JSON of a run's measures, the same in `wadc simulate`'s summary and grid_sim's report.
#pragma once

#include <nlohmann/json.hpp>

#include "core/simulation.hpp"

namespace wadc::cli {

nlohmann::json MetricsJson(const TrajectoryMetrics& m);

}  // namespace wadc::cli
