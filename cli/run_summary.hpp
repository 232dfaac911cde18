// What `wadc launch`'s summary makes of a run's reports (grid_sim.json and each agent's
// <agent>.json): per-link delays and losses, the agents' mean step profile, the CPU a step
// took, the attack and check counts, and whether a report can be read at all.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/control/wams_attack.hpp"
#include "core/io/case.hpp"

namespace wadc::cli {

// Per WAMS link (SG), over every actuator that used it but the SG's own (its state comes
// undelayed, no link between): the delay applied and the losses.
nlohmann::json LinkSummary(const std::vector<nlohmann::json>& agents);
// "G1 0.01 0.0, G2 0.01 0.0, ...", in the case's order: the delay each link had (its range
// over the actuators that used it, when they differ) and the share of its packets lost.
std::string LinkLine(const nlohmann::json& links, const Case& c);
// grid_sim's moments (up, agents ready, steps began) in seconds after the launch began, and
// the stop: from its last step to the last process's end. Empty without them.
nlohmann::json Timeline(const nlohmann::json& grid, double launched_unix_s, double ended_unix_s);
// The agents' step profiles (process/step_profile.hpp), each phase's time and each input's
// arrival percentiles averaged over the agents that reported one.
nlohmann::json MeanProfile(const std::vector<nlohmann::json>& reports);
// The CPU the run's processes spent a step, summed over grid_sim and the agents (each
// process's every thread, user and system), and their context switches: over the machine's
// cores, the least wall time a step can take however the work is scheduled.
nlohmann::json CpuPerStep(const nlohmann::json& grid, const std::vector<nlohmann::json>& reports);
// What the attacks and the sample checks did, summed over every agent's links (the same
// counts as `wadc simulate`'s summary).
LinkTampering WamsTotals(const std::vector<nlohmann::json>& reports);
// Why the functions above cannot read an agent's report (another version's, or a spoiled
// file: nlohmann's message, naming the key it missed), empty when they can. A report that
// cannot be read is left out and named rather than ending the summary.
std::string UnreadableBecause(const nlohmann::json& report);

}  // namespace wadc::cli
