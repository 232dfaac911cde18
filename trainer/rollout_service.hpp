// SGDmax's rollouts over DDS (docs/architecture.md, wadc/train/*): the trainer publishes the
// statistics of xi' once (wadc/train/setup) and the M gain evaluations of every iteration as
// requests (wadc/train/request), each addressed to one worker in turn; `trainer worker` processes
// evaluate them on their own copy of the training objective and answer (wadc/train/result).
// A worker draws an iteration's disturbances from the iteration's seed, and the trainer sums
// the estimate in sample order, so training over DDS ends with the K of in-process training
// bit for bit, whichever workers answered: the requests of a worker that leaves (it says
// so, or its results stop coming) go to the others.
#pragma once

#include <string>
#include <vector>

#include "core/learning/training.hpp"

namespace wadc::trainer {

struct RolloutServiceOptions {
  int domain_id = 0;
  std::vector<std::string> profile_files;  // participant and topics (no WAMS links)
  std::string security_dir;                // DDS Security (--secure); empty: none
  int workers = 1;                         // the trainer waits for this many before iteration 0
  double startup_timeout_s = 60.0;         // wall clock: workers discovered, set up and ready
  double result_timeout_s = 60.0;          // wall clock: longest wait for one iteration's results
};

// The participant and topic profiles the trainer and its workers load by default.
std::vector<std::string> TrainingProfileFiles(const std::string& participant_file);

// For Train(): an objective that sends the M evaluations of each iteration to the workers
// and evaluates K itself, the exact expectations and the admissibility locally. Throws
// CommunicationError naming the workers missing when they do not come, or when none is left
// to answer.
DistributeFn DistributeOverDds(const TrainingScenario& s, const RolloutServiceOptions& options);

// A rollout worker named `name` ("worker-1"): serves the trainer's requests until the
// trainer says it finished or goes away, or SIGINT/SIGTERM. Throws InputError when the
// trainer trains another scenario than `s` (the files differ), CommunicationError when no
// trainer comes.
void RunRolloutWorker(const TrainingScenario& s, const std::string& name,
                      const RolloutServiceOptions& options);

}  // namespace wadc::trainer
