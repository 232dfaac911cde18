// The roles of a secure run as DDS Security permissions (docs/security.md): which identities
// `wadc security init` makes for a scenario and which topics each may publish and subscribe.
// The role table in permissions.cpp is the one place these rules are written.
#pragma once

#include <string>
#include <vector>

#include "core/simulation/scenario.hpp"

namespace wadc::process {

// What one identity may do: topic names or fnmatch expressions ('*' matches '/' too).
struct TopicGrant {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

struct IdentityGrant {
  std::string identity;  // the certificate's CN and its folder in the security folder
  TopicGrant topics;
};

// grid_sim, each agent of AllAgents(s), the trainer, `workers` trainer workers, the sweep
// of `wadc reproduce --workers` and `workers` scenario workers, in that order.
std::vector<IdentityGrant> SecureIdentities(const Scenario& s, int workers);

// The identity of a worker named `worker` ("worker-2"): both services name their workers
// alike, but a trainer worker and a scenario worker write different results.
std::string TrainerWorkerIdentity(const std::string& worker);
std::string ScenarioWorkerIdentity(const std::string& worker);

}  // namespace wadc::process
