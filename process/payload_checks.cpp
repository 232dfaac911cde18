#include "process/payload_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "core/models/machine_model.hpp"
#include "core/simulation/simulation.hpp"

namespace wadc::process {
namespace {

// A restarted agent gives up on grid_sim after max(10 s, 10 deadlines) of silence
// (agent/agent.cpp): a sample older than that is no process's late one.
long LagSteps(const Scenario& s) {
  return std::lround(std::max(10.0, 10.0 * s.launch.command_deadline_s) / s.step_s);
}

// grid_sim's step t is the newest measurement out: no agent can have commanded a later one.
StepWindow CommandWindow(const Scenario& s) { return {0, LagSteps(s), NumSteps(s)}; }

// A frame can be ahead of the agent's newest measurement: of step t + 1 where it overtook
// measurement t + 1 on the way (another writer), more where grid_sim stepped on without
// this agent (realtime's clock, or lockstep after a missed deadline: a restarted agent's
// readers catch up one by one). By how much is bounded by a command deadline: an agent
// further behind has its commands refused as late anyway.
StepWindow PmuWindow(const Scenario& s) {
  const long lead = std::max(1L, std::lround(s.launch.command_deadline_s / s.step_s));
  return {lead, LagSteps(s), NumSteps(s)};
}

std::optional<Refusal> ValueRefusal(double value) {
  if (!std::isfinite(value)) return Refusal::kNotFinite;
  if (std::abs(value) > kHugeMagnitude) return Refusal::kHuge;
  return std::nullopt;
}

}  // namespace

const char* RefusalName(Refusal r) {
  // In the enum's order.
  static constexpr const char* kNames[] = {"malformed",  "not_owned",     "other_area",
                                           "wrong_area", "out_of_window", "not_finite",
                                           "huge",       "flood"};
  return kNames[static_cast<int>(r)];
}

bool PayloadChecksOn() {
  const char* off = std::getenv("WADC_TEST_ONLY_NO_PAYLOAD_CHECKS");
  return off == nullptr || std::strcmp(off, "1") != 0;
}

bool RefusalCounts::Add(const std::string& source, Refusal r) { return ++counts_[source][r] == 1; }

long RefusalCounts::count(const std::string& source, Refusal r) const {
  const auto of_source = counts_.find(source);
  if (of_source == counts_.end()) return 0;
  const auto n = of_source->second.find(r);
  return n == of_source->second.end() ? 0 : n->second;
}

nlohmann::json RefusalCounts::Json() const {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [source, reasons] : counts_) {
    for (const auto& [reason, n] : reasons) out[source][RefusalName(reason)] = n;
  }
  return out;
}

nlohmann::json SumRefusals(const std::vector<nlohmann::json>& refused) {
  nlohmann::json total = nlohmann::json::object();
  for (const nlohmann::json& one : refused) {
    if (!one.is_object()) continue;
    for (const auto& [source, reasons] : one.items()) {
      nlohmann::json& sum = total[source];
      for (const auto& [reason, n] : reasons.items())
        sum[reason] = (sum.contains(reason) ? sum[reason].get<long>() : 0L) + n.get<long>();
    }
  }
  return total;
}

std::string RefusalLine(const nlohmann::json& refused) {
  std::string line;
  for (const auto& [source, reasons] : refused.items()) {
    for (const auto& [reason, n] : reasons.items())
      line += fmt::format("{}{} {} {}", line.empty() ? "" : ", ", source, reason, n.get<long>());
  }
  return line.empty() ? "" : "refused: " + line;
}

bool StepWindow::Admits(long newest_step, long step) const {
  if (newest_step < 0) return step >= 0 && step < horizon_steps;
  return step <= newest_step + lead_steps && step >= newest_step - lag_steps;
}

bool OncePerStep::First(int key, long step, long oldest_step) {
  while (!seen_.empty() && seen_.begin()->first < oldest_step) seen_.erase(seen_.begin());
  return seen_.emplace(step, key).second;
}

CommandChecks::CommandChecks(const Scenario& s, const AgentSpec& agent, bool on)
    : owned_(s.grid.generators.size() + s.grid.vscs.size(), false),
      window_(CommandWindow(s)),
      on_(on) {
  for (int l : agent.control_nodes) owned_[l] = true;
}

std::optional<Refusal> CommandChecks::Check(int node, long step, double value, long newest_step) {
  if (node < 0 || node >= static_cast<int>(owned_.size())) return Refusal::kMalformed;
  if (!std::isfinite(value)) return Refusal::kNotFinite;  // the plant's solver needs finite u
  if (!on_) return std::nullopt;
  if (!owned_[node]) return Refusal::kNotOwned;
  if (!window_.Admits(newest_step, step)) return Refusal::kOutOfWindow;
  if (const auto bad = ValueRefusal(value)) return bad;
  if (!once_.First(node, step, newest_step - window_.lag_steps)) return Refusal::kFlood;
  return std::nullopt;
}

PmuChecks::PmuChecks(const Scenario& s, int area_id, bool on)
    : area_id_(area_id), of_area_(s.grid.generators.size()), window_(PmuWindow(s)), on_(on) {
  for (std::size_t g = 0; g < of_area_.size(); ++g)
    of_area_[g] = s.grid.AreaOfGenerator(static_cast<int>(g)) == area_id;
}

std::optional<Refusal> PmuChecks::CheckFrame(int area_id, long step, long newest_step) const {
  if (!on_) return std::nullopt;
  if (area_id != area_id_) return Refusal::kWrongArea;
  if (!window_.Admits(newest_step, step)) return Refusal::kOutOfWindow;
  return std::nullopt;
}

std::optional<Refusal> PmuChecks::CheckSample(int generator, long step, const double* states,
                                              bool valid, long newest_step) {
  if (generator < 0 || generator >= static_cast<int>(of_area_.size())) return Refusal::kMalformed;
  if (!on_) return std::nullopt;
  if (!of_area_[generator]) return Refusal::kOtherArea;
  for (int q = 0; valid && q < kWadcStatesPerGenerator; ++q) {
    if (const auto bad = ValueRefusal(states[q])) return bad;
  }
  if (!once_.First(generator, step, newest_step - window_.lag_steps)) return Refusal::kFlood;
  return std::nullopt;
}

}  // namespace wadc::process
