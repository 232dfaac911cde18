// What the trainer and its rollout workers put on the wadc/train/* topics and take off them:
// the statistics of xi' (setup), a gain evaluation's result, the statuses, the scenario's
// fingerprint by which a worker knows the trainer trains its own scenario.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "comm/endpoints.hpp"
#include "core/learning/training_scenario.hpp"
#include "core/stopwatch.hpp"

namespace wadc::trainer {

using Clock = SteadyClock;

inline constexpr const char* kTrainerName = "trainer";
// How long a loop waits for data before it looks at its timeouts and the stop signal.
inline constexpr auto kPoll = std::chrono::milliseconds(100);

// The wadc/train/* topics: the statistics of xi' (the setup), the rollouts' requests and
// results.
inline constexpr comm::ServiceTopics kTrainTopics{
    comm::topic::kTrainSetup, comm::topic::kTrainRequest, comm::topic::kTrainResult};
using TrainerEndpoints = comm::ServiceEndpoints<comm::SetupWriter, comm::RequestWriter,
                                                comm::ResultReader, comm::StatusWriter>;
using WorkerEndpoints = comm::ServiceEndpoints<comm::SetupReader, comm::RequestReader,
                                               comm::ResultWriter, comm::StatusWriter>;

// The training scenario's files (scenario and case), hashed.
std::string TrainingFingerprint(const TrainingScenario& s);

// The status of the trainer or of a worker (`role`).
void WriteStatus(comm::StatusWriter& writer, const std::string& name, msg::ProcessRole role,
                 msg::AgentState state, const std::string& message);

msg::TrainingSetup SetupMessage(const TrainingScenario& s, const PerturbationStatistics& stats);
// Throws InputError naming the topic when the sizes do not agree.
PerturbationStatistics StatisticsOf(const msg::TrainingSetup& m);

msg::RolloutResult ResultMessage(std::uint64_t request, const std::string& worker,
                                 const Evaluation& e);
Evaluation EvaluationOf(const msg::RolloutResult& r);

}  // namespace wadc::trainer
