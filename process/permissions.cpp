#include "process/permissions.hpp"

#include <algorithm>
#include <map>

#include "comm/participant.hpp"
#include "process/roles.hpp"

namespace wadc::process {
namespace {

namespace topic = comm::topic;

// Each agent's own streams, one topic each so that a permission can name them
// (comm::topic::PmuOfArea, CommandOf, ReportOf): its area's PMU frames (an area agent's name
// is area-<k>, k the case's area id), its actuators' commands and its report. "{agent}"
// stands for the agent's name.
const std::string kOwnPmu = std::string(topic::kPmu) + "/{agent}";
const std::string kOwnCommand = std::string(topic::kCommand) + "/{agent}";
const std::string kOwnReport = std::string(topic::kReport) + "/{agent}";
const std::string kAnyPmu = std::string(topic::kPmu) + "/*";
const std::string kAnyCommand = std::string(topic::kCommand) + "/*";
const std::string kAnyReport = std::string(topic::kReport) + "/*";

// THE ROLE TABLE: what each role may publish and subscribe; nothing else is granted.
const std::map<std::string, TopicGrant>& RoleTable() {
  static const std::map<std::string, TopicGrant> table = {
      {"grid_sim",
       {{topic::kMeasurement, topic::kClock, topic::kPolicy},
        {kAnyCommand, topic::kStatus, kAnyReport}}},
      {"area agent",
       {{kOwnPmu, kOwnCommand, topic::kStatus, kOwnReport},
        {topic::kMeasurement, topic::kClock, topic::kPolicy, kAnyPmu}}},
      {"vsc agent",
       {{kOwnCommand, topic::kStatus, kOwnReport},
        {topic::kMeasurement, topic::kClock, topic::kPolicy, kAnyPmu}}},
      {"trainer",
       {{topic::kTrainSetup, topic::kTrainRequest, topic::kStatus},
        {topic::kTrainResult, topic::kStatus}}},
      {"trainer worker",
       {{topic::kTrainResult, topic::kStatus}, {topic::kTrainSetup, topic::kTrainRequest}}},
      {"sweep", {{topic::kRunCase, topic::kRunRequest}, {topic::kRunResult, topic::kStatus}}},
      {"scenario worker",
       {{topic::kRunResult, topic::kStatus}, {topic::kRunCase, topic::kRunRequest}}},
  };
  return table;
}

std::string WithAgent(std::string expression, const std::string& agent) {
  const std::string placeholder = "{agent}";
  const std::size_t at = expression.find(placeholder);
  if (at != std::string::npos) expression.replace(at, placeholder.size(), agent);
  return expression;
}

IdentityGrant GrantOf(const std::string& role, const std::string& identity) {
  TopicGrant grant = RoleTable().at(role);
  for (auto* list : {&grant.publish, &grant.subscribe}) {
    std::transform(list->begin(), list->end(), list->begin(),
                   [&](const std::string& e) { return WithAgent(e, identity); });
  }
  return {identity, grant};
}

std::string RoleOfAgent(const AgentSpec& a) {
  return a.command.front() == "area_agent" ? "area agent" : "vsc agent";
}

}  // namespace

std::string TrainerWorkerIdentity(const std::string& worker) { return "trainer-" + worker; }
std::string ScenarioWorkerIdentity(const std::string& worker) { return "scenario-" + worker; }

std::vector<IdentityGrant> SecureIdentities(const Scenario& s, int workers) {
  std::vector<IdentityGrant> all = {GrantOf("grid_sim", "grid_sim")};
  for (const AgentSpec& a : AllAgents(s)) all.push_back(GrantOf(RoleOfAgent(a), a.name));
  all.push_back(GrantOf("trainer", "trainer"));
  for (int w = 1; w <= workers; ++w) {
    all.push_back(GrantOf("trainer worker", TrainerWorkerIdentity("worker-" + std::to_string(w))));
  }
  all.push_back(GrantOf("sweep", "sweep"));
  for (int w = 1; w <= workers; ++w) {
    all.push_back(
        GrantOf("scenario worker", ScenarioWorkerIdentity("worker-" + std::to_string(w))));
  }
  return all;
}

}  // namespace wadc::process
