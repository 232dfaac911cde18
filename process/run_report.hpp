// The JSON of a run's measures, the same in `wadc simulate`'s summary and grid_sim's report,
// and of what attacks and sample checks did to WAMS samples, the same in that summary and
// the agents' reports.
#pragma once

#include <nlohmann/json.hpp>

#include "core/simulation/simulation.hpp"

namespace wadc::process {

// With the inter-area modes the run showed (InterAreaModesSeen), the three most energetic.
nlohmann::json MetricsJson(const TrajectoryMetrics& m, const std::vector<Mode>& modes);
// "inter-area mode seen: 0.61 Hz, damping 0.214" or why none was.
std::string ModeSeenLine(const nlohmann::json& measures);
// <run_dir>/<agent>.json: where an agent's end-of-run report goes.
std::string AgentReportPath(const std::string& run_dir, const std::string& agent);
// {"samples_attacked": n, "samples_refused": {"out_of_bounds", "too_fast", "stale"}}
nlohmann::json TamperingJson(const LinkTampering& t);
// "WAMS: 120 samples attacked; refused 0 out of bounds, 3 too fast, 40 stale", empty when
// nothing was attacked or refused.
std::string TamperingLine(const LinkTampering& t);

}  // namespace wadc::process
