#include "cli/run_summary.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <thread>

namespace wadc::cli {

nlohmann::json LinkSummary(const std::vector<nlohmann::json>& agents) {
  struct Link {
    double delay_min = 1e9, delay_max = 0;
    long lost = 0, used = 0;
    double age_max = 0;
  };
  std::map<std::string, Link> links;
  for (const nlohmann::json& a : agents) {
    if (!a.is_object()) continue;  // an agent that died (or still runs, started by hand)
    for (const nlohmann::json& act : a.value("actuators", nlohmann::json::array())) {
      for (const nlohmann::json& l : act.at("links")) {
        const std::string generator = l.at("generator").get<std::string>();
        if (act.at("node").get<std::string>() == generator + ".dV") continue;
        Link& s = links[generator];
        s.delay_min = std::min(s.delay_min, l.at("delay_s").get<double>());
        s.delay_max = std::max(s.delay_max, l.at("delay_s").get<double>());
        s.lost += l.at("packets_lost").get<long>();
        s.used += l.at("steps_used").get<long>();
        s.age_max = std::max(s.age_max, l.at("max_age_s").get<double>());
      }
    }
  }
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [g, s] : links) {
    out[g] = {{"delay_s_min", s.delay_min},
              {"delay_s_max", s.delay_max},
              {"loss_rate", s.used > 0 ? static_cast<double>(s.lost) / s.used : 0.0},
              {"max_sample_age_s", s.age_max}};
  }
  return out;
}

std::string LinkLine(const nlohmann::json& links, const Case& c) {
  std::vector<std::string> parts;
  for (const Generator& g : c.generators) {
    if (!links.contains(g.id)) continue;
    const nlohmann::json& l = links[g.id];
    const double lo = l["delay_s_min"], hi = l["delay_s_max"];
    const std::string delay =
        lo == hi ? fmt::format("{:.2f}", lo) : fmt::format("{:.2f}-{:.2f}", lo, hi);
    parts.push_back(fmt::format("{} {} {:.1f}", g.id, delay, 100.0 * l["loss_rate"].get<double>()));
  }
  return fmt::format("{}", fmt::join(parts, ", "));
}

nlohmann::json Timeline(const nlohmann::json& grid, double launched_unix_s, double ended_unix_s) {
  if (!grid.is_object() || !grid.contains("timeline_unix_s")) return nlohmann::json::object();
  const nlohmann::json& tl = grid["timeline_unix_s"];
  for (const char* key : {"up", "agents_ready", "steps_began", "steps_ended"}) {
    if (!tl.contains(key)) return nlohmann::json::object();
  }
  return {{"grid_sim_up", tl["up"].get<double>() - launched_unix_s},
          {"agents_ready", tl["agents_ready"].get<double>() - launched_unix_s},
          {"steps_began", tl["steps_began"].get<double>() - launched_unix_s},
          {"stop", ended_unix_s - tl["steps_ended"].get<double>()}};
}

nlohmann::json MeanProfile(const std::vector<nlohmann::json>& reports) {
  nlohmann::json mean = {{"steps", 0L},
                         {"ms_per_step", nlohmann::json::object()},
                         {"arrival_ms", nlohmann::json::object()}};
  std::map<std::string, int> arrivals;
  int n = 0;
  for (const nlohmann::json& r : reports) {
    if (!r.is_object() || !r.contains("step_profile")) continue;
    const nlohmann::json& p = r.at("step_profile");
    ++n;
    mean["steps"] = std::max(mean["steps"].get<long>(), p.at("steps").get<long>());
    for (const auto& [phase, ms] : p.at("ms_per_step").items()) {
      mean["ms_per_step"][phase] = mean["ms_per_step"].value(phase, 0.0) + ms.get<double>();
    }
    for (const auto& [source, a] : p.at("arrival_ms").items()) {
      nlohmann::json& sum = mean["arrival_ms"][source];
      if (arrivals[source]++ == 0) sum = {{"p50", 0.0}, {"p99", 0.0}, {"max", 0.0}};
      for (const char* q : {"p50", "p99", "max"})
        sum[q] = sum[q].get<double>() + a.at(q).get<double>();
    }
  }
  for (auto& [phase, ms] : mean["ms_per_step"].items()) ms = ms.get<double>() / std::max(n, 1);
  for (auto& [source, a] : mean["arrival_ms"].items()) {
    for (auto& [q, v] : a.items()) v = v.get<double>() / arrivals[source];
  }
  return mean;
}

nlohmann::json CpuPerStep(const nlohmann::json& grid, const std::vector<nlohmann::json>& reports) {
  double agents_ms = 0.0, switches = 0.0;
  double grid_ms = 0.0;
  const auto add = [&](const nlohmann::json& r, double* ms) {
    if (!r.is_object() || !r.contains("step_profile")) return;
    const nlohmann::json& p = r.at("step_profile");
    if (!p.contains("cpu_ms_per_step")) return;
    *ms += p.at("cpu_ms_per_step").get<double>();
    for (const auto& [kind, n] : p.at("context_switches_per_step").items())
      switches += n.get<double>();
  };
  add(grid, &grid_ms);
  for (const nlohmann::json& r : reports) add(r, &agents_ms);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  return {{"grid_sim_ms_per_step", grid_ms},
          {"agents_ms_per_step", agents_ms},
          {"all_ms_per_step", grid_ms + agents_ms},
          {"context_switches_per_step", switches},
          {"cores", cores},
          {"least_wall_ms_per_step", (grid_ms + agents_ms) / cores}};
}

LinkTampering WamsTotals(const std::vector<nlohmann::json>& reports) {
  LinkTampering total;
  for (const nlohmann::json& a : reports) {
    if (!a.is_object()) continue;
    for (const nlohmann::json& act : a.value("actuators", nlohmann::json::array())) {
      for (const nlohmann::json& l : act.at("links")) {
        const nlohmann::json& refused = l.at("samples_refused");
        total += {l.at("samples_attacked").get<long>(), refused.at("out_of_bounds").get<long>(),
                  refused.at("too_fast").get<long>(), refused.at("stale").get<long>()};
      }
    }
  }
  return total;
}

std::string UnreadableBecause(const nlohmann::json& report) {
  try {
    LinkSummary({report});
    MeanProfile({report});
    CpuPerStep(nullptr, {report});
    WamsTotals({report});
    for (const char* count : {"messages_written", "messages_taken", "peak_rss_kib"}) {
      static_cast<void>(report.value(count, 0L));
    }
  } catch (const nlohmann::json::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace wadc::cli
