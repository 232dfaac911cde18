// What a receiver admits from a topic, checked against who owns the topic (docs/security.md,
// "Threat model"). DDS Security decides who may write a topic; these checks decide what a
// writer may put in it: grid_sim takes from agent A's command topic only commands for A's
// control nodes, an agent takes from area k's PMU topic only frames of area k that carry
// area k's SGs; both refuse steps the run cannot have made yet or long past, more samples
// for a node and step than the run's processes send (one), and values that are not
// finite or huge. No DDS here: the processes call it for each sample they take.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/simulation/scenario.hpp"
#include "process/roles.hpp"

namespace wadc::process {

// Why a sample was not applied.
enum class Refusal {
  kMalformed,    // its sequences' lengths disagree, or a node or SG index the case lacks
  kNotOwned,     // a command for a control node the topic's agent does not own
  kOtherArea,    // a PMU sample of an SG of another area than the topic's
  kWrongArea,    // a PMU frame whose area id is not its topic's
  kOutOfWindow,  // a step after the newest the run has made, or long past
  kNotFinite,    // a value that is NaN or infinite (a PMU sample: one flagged valid)
  kHuge,         // a value beyond kHugeMagnitude
  kFlood,        // a second sample for the same node or SG and step
};
// "malformed", "not_owned", "other_area", "wrong_area", "out_of_window", "not_finite",
// "huge", "flood": the keys of the reports.
const char* RefusalName(Refusal r);

// A magnitude no command (pu) nor state deviation (rad, rad/s, pu) of a plant that has not
// failed comes near: beyond it a value is garbage, not a measurement or an input. The
// physical bounds are the scenario's sample_checks.max_abs.
inline constexpr double kHugeMagnitude = 1e3;

// The test-only switch: with the environment variable WADC_TEST_ONLY_NO_PAYLOAD_CHECKS=1
// only the malformed and the non-finite commands are refused (what grid_sim needs not to
// crash), so that a test can show what the checks stop. Never set it in a real run.
bool PayloadChecksOn();

// The refusals of one process, per source (the topic a sample came on) and reason.
class RefusalCounts {
 public:
  // Counts one; true the first time for this source and reason (log that one).
  bool Add(const std::string& source, Refusal r);
  long count(const std::string& source, Refusal r) const;
  // {"<topic>": {"<reason>": n, ...}, ...}; {} when nothing was refused.
  nlohmann::json Json() const;

 private:
  std::map<std::string, std::map<Refusal, long>> counts_;
};
// The reports' counts summed: a topic several agents read counts in each of them.
nlohmann::json SumRefusals(const std::vector<nlohmann::json>& refused);
// "refused: wadc/control/command/area-3 not_owned 200, ..." or empty when none.
std::string RefusalLine(const nlohmann::json& refused);

// The steps a receiver admits around the newest step it has seen: none after it by more
// than `lead_steps` (no process of the run has made them), none older than `lag_steps`
// (long past any deadline: a sample that old is no late one but a replay or garbage).
// Before it has seen a step, any step of the run.
struct StepWindow {
  long lead_steps = 0;
  long lag_steps = 0;
  long horizon_steps = 0;
  bool Admits(long newest_step, long step) const;
};

// One admission per (node or SG, step); what is older than the window is forgotten.
class OncePerStep {
 public:
  // True the first time for (key, step).
  bool First(int key, long step, long oldest_step);

 private:
  std::set<std::pair<long, int>> seen_;  // (step, key): by step first, to forget the oldest
};

// What grid_sim admits from one agent's command topic.
class CommandChecks {
 public:
  CommandChecks(const Scenario& s, const AgentSpec& agent, bool on);
  // Why the command of node `node` for `step` is not applied (nullopt: it is), grid_sim at
  // step `newest_step`. A command admitted for a (node, step) refuses the next as flood.
  std::optional<Refusal> Check(int node, long step, double value, long newest_step);

 private:
  std::vector<bool> owned_;  // by node, u's order
  StepWindow window_;
  bool on_;
  OncePerStep once_;
};

// What an agent admits from area `area_id`'s PMU topic.
class PmuChecks {
 public:
  PmuChecks(const Scenario& s, int area_id, bool on);
  // The frame's header: its area id and step, the agent at `newest_step` (-1: none yet). A
  // frame may be ahead of the agent's newest measurement by a command deadline's steps.
  std::optional<Refusal> CheckFrame(int area_id, long step, long newest_step) const;
  // One SG's sample of an admitted frame: `states` its 4 values, `valid` its quality flag
  // (a sample flagged invalid is the PMU's own verdict and may hold anything).
  std::optional<Refusal> CheckSample(int generator, long step, const double* states, bool valid,
                                     long newest_step);

 private:
  int area_id_;
  std::vector<bool> of_area_;  // by SG
  StepWindow window_;
  bool on_;
  OncePerStep once_;
};

}  // namespace wadc::process
