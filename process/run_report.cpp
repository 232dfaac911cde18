#include "process/run_report.hpp"

#include <fmt/format.h>

namespace wadc::process {

nlohmann::json MetricsJson(const TrajectoryMetrics& m, const std::vector<Mode>& modes) {
  nlohmann::json seen = nlohmann::json::array();
  for (std::size_t i = 0; i < std::min<std::size_t>(3, modes.size()); ++i) {
    seen.push_back({{"freq_hz", modes[i].freq_hz}, {"damping", modes[i].damping}});
  }
  return {{"r0", m.r0()},
          {"state_cost", m.state_cost},
          {"input_cost", m.input_cost},
          {"msfd_hz2", m.msfd_hz2},
          {"max_frequency_deviation_hz", m.max_frequency_deviation_hz},
          {"msfd_coi_hz2", m.msfd_coi_hz2},
          {"max_coi_deviation_hz", m.max_coi_deviation_hz},
          {"inter_area_modes_seen", seen}};
}

std::string ModeSeenLine(const nlohmann::json& measures) {
  const nlohmann::json& seen = measures["inter_area_modes_seen"];
  if (seen.empty())
    return "inter-area mode seen: none (run shorter than 5 s after the disturbance, or failed)";
  return fmt::format(
      "inter-area mode seen: {:.3f} Hz, damping {:.3f} (Prony, bus frequencies after the "
      "disturbance)",
      seen[0]["freq_hz"].get<double>(), seen[0]["damping"].get<double>());
}

std::string AgentReportPath(const std::string& run_dir, const std::string& agent) {
  return run_dir + "/" + agent + ".json";
}

nlohmann::json TamperingJson(const LinkTampering& t) {
  return {{"samples_attacked", t.attacked},
          {"samples_refused",
           {{"out_of_bounds", t.out_of_bounds}, {"too_fast", t.too_fast}, {"stale", t.stale}}}};
}

std::string TamperingLine(const LinkTampering& t) {
  if (t.attacked + t.out_of_bounds + t.too_fast + t.stale == 0) return "";
  return fmt::format("WAMS: {} samples attacked; refused {} out of bounds, {} too fast, {} stale",
                     t.attacked, t.out_of_bounds, t.too_fast, t.stale);
}

}  // namespace wadc::process
