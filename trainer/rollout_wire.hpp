// What the trainer and its rollout workers put on the wadc/train/* topics and take off them:
// the statistics of xi' (setup), a gain evaluation's result, the statuses, the scenario's
// fingerprint by which a worker knows the trainer trains its own scenario.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "comm/endpoints.hpp"
#include "core/learning/training_scenario.hpp"

namespace wadc::trainer {

using Clock = std::chrono::steady_clock;

inline constexpr const char* kTrainerName = "trainer";
// How long a loop waits for data before it looks at its timeouts and the stop signal.
inline constexpr auto kPoll = std::chrono::milliseconds(100);

double SecondsSince(Clock::time_point t0);

// The endpoints of the wadc/train/* topics and of the status topic, from either side:
// the trainer writes the setup and the requests and reads the results, a worker the reverse.
template <class Setup, class Requests, class Results>
struct TrainingEndpoints {
  TrainingEndpoints(const std::string& name, int domain_id, const std::vector<std::string>& profile_files,
                    const comm::SecureIdentity& security)
      : participant(name, domain_id, profile_files, nullptr, security),
        setup(participant, comm::topic::kTrainSetup, comm::topic::kTrainSetup),
        requests(participant, comm::topic::kTrainRequest, comm::topic::kTrainRequest),
        results(participant, comm::topic::kTrainResult, comm::topic::kTrainResult),
        status(participant, comm::topic::kStatus, comm::topic::kStatus) {}
  comm::Participant participant;
  Setup setup;
  Requests requests;
  Results results;
  comm::StatusWriter status;
  comm::DataWaiter waiter;
};
using TrainerEndpoints = TrainingEndpoints<comm::SetupWriter, comm::RequestWriter, comm::ResultReader>;
using WorkerEndpoints = TrainingEndpoints<comm::SetupReader, comm::RequestReader, comm::ResultWriter>;

// The training scenario's files (scenario and case), hashed.
std::string TrainingFingerprint(const TrainingScenario& s);

// The status of the trainer or of a worker (`role`).
void WriteStatus(comm::StatusWriter& writer, const std::string& name, msg::ProcessRole role,
                 msg::AgentState state, const std::string& message);

msg::TrainingSetup SetupMessage(const TrainingScenario& s, const PerturbationStatistics& stats);
// Throws InputError naming the topic when the sizes do not agree.
PerturbationStatistics StatisticsOf(const msg::TrainingSetup& m);

msg::RolloutResult ResultMessage(std::uint64_t request, const std::string& worker, const Evaluation& e);
Evaluation EvaluationOf(const msg::RolloutResult& r);

}  // namespace wadc::trainer
