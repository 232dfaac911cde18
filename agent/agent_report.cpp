#include "agent/agent_report.hpp"

#include <algorithm>

#include "core/percentile.hpp"
#include "process/run_report.hpp"

namespace wadc::agent {
namespace {

constexpr std::size_t kLatencySamples = 200000;  // per link

}  // namespace

nlohmann::json ActuatorReport(const Actuator& a, const Case& c, double step_s,
                              const comm::LinkEmulation* transport) {
  const NodeChannel& channel = a.channel();
  nlohmann::json links = nlohmann::json::array();
  for (int i : a.used_links()) {
    const LinkRecord& r = a.record(i);
    const bool emulated = transport && i != channel.node().generator;
    nlohmann::json link = {
        {"generator", c.generators[i].id},
        {"delay_s", emulated ? transport->delay_s(i) : channel.DelaySteps(i) * step_s},
        {"packets_lost", emulated ? transport->counts()[i].dropped : channel.LostPackets(i)},
        {"steps_used", r.used},
        {"steps_link_down", r.down},
        {"mean_age_s", r.aged > 0 ? r.age_sum_s / r.aged : 0.0},
        {"min_age_s", r.aged > 0 ? r.age_min_s : 0.0},
        {"max_age_s", r.age_max_s}};
    link.update(process::TamperingJson(channel.Tampering(i)));
    links.push_back(link);
  }
  return {{"node", channel.node().id},
          {"policy_version", a.version()},
          {"steps_commanded", a.steps_commanded()},
          {"links", links}};
}

void LatencyLog::Add(int generator, double ms) {
  std::vector<double>& link = ms_[generator];
  if (link.size() < kLatencySamples) link.push_back(ms);
}

nlohmann::json LatencyLog::PerLink(const Case& c, const comm::LinkEmulation* transport) const {
  nlohmann::json out = nlohmann::json::array();
  const std::vector<comm::LinkEmulation::LinkCount> counts =
      transport ? transport->counts() : std::vector<comm::LinkEmulation::LinkCount>{};
  for (std::size_t g = 0; g < ms_.size(); ++g) {
    const std::vector<double>& l = ms_[g];
    if (l.empty()) continue;
    nlohmann::json link = {{"generator", c.generators[g].id},
                           {"samples", l.size()},
                           {"min_ms", *std::min_element(l.begin(), l.end())},
                           {"p50_ms", Percentile(l, 0.5)},
                           {"p99_ms", Percentile(l, 0.99)}};
    if (transport) {
      link["emulated_delay_s"] = transport->delay_s(static_cast<int>(g));
      link["emulated_loss"] = transport->loss(static_cast<int>(g));
      link["datagrams_delayed"] = counts[g].delayed;
      link["datagrams_dropped"] = counts[g].dropped;
    }
    out.push_back(link);
  }
  return out;
}

nlohmann::json LatencyLog::Overall() const {
  std::vector<double> all;
  for (const std::vector<double>& l : ms_) all.insert(all.end(), l.begin(), l.end());
  return {{"p50", Percentile(all, 0.5)},
          {"p99", Percentile(all, 0.99)},
          {"p999", Percentile(all, 0.999)},
          {"samples", all.size()}};
}

}  // namespace wadc::agent
