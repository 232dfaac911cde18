// A sweep's runs over DDS (docs/architecture.md, wadc/experiment/*): the sweep (wadc reproduce
// --workers N) sends each run of a design on a test scenario as a request addressed to one
// scenario worker, a few under way per worker, the next as each result comes; the worker runs
// it with core's RunDesign, as the sweep would in-process, and answers with the measures.
// A request carries the scenario's text, the gain's numbers and the design's settings, and
// names its case, whose text goes out once per case file (wadc/experiment/case), nothing by
// path, so that a worker on any host can run it; a run's measures depend on nothing else, so
// the tables are those of an in-process sweep whichever worker ran what. The workers are a
// process::WorkerPool: the requests of a worker that leaves (it says so, or it falls
// silent) go to the others.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/experiments/sweep.hpp"

namespace wadc::scenario_worker {

struct ScenarioServiceOptions {
  int domain_id = 0;
  std::vector<std::string> profile_files;  // participant and topics
  std::string security_dir;                // DDS Security (--secure); empty: none
  int workers = 1;                         // the sweep waits for this many before its first run
  double startup_timeout_s = 60.0;         // wall clock: workers ready, or a worker's sweep found
  double result_timeout_s = 120.0;         // wall clock: the longest the sweep waits for any result
};

// The participant (default: loopback and shared memory) and topic profiles of both sides.
std::vector<std::string> ScenarioServiceProfileFiles(const std::string& participant_file);

// The sweep's side: waits for `workers` scenario workers on construction (throws
// CommunicationError naming how many came) and keeps its participant until destroyed, so
// that one set of workers serves every study of a reproduce run; workers end when it goes.
class SweepOverDds {
 public:
  explicit SweepOverDds(const ScenarioServiceOptions& options);
  ~SweepOverDds();
  SweepOverDds(const SweepOverDds&) = delete;
  SweepOverDds& operator=(const SweepOverDds&) = delete;

  // For SweepOptions::runs; valid while this object lives. Throws CommunicationError when no
  // worker is left, and the error of a run (InputError, SolverError) as in-process.
  RunsFn Runs();

 private:
  class Client;
  std::unique_ptr<Client> client_;
};

// A scenario worker named `name` ("worker-1"): writes each request's scenario and case under
// `scratch_dir` and runs it, until the sweep it served goes away or SIGINT/SIGTERM. Throws
// CommunicationError when no sweep comes within the startup timeout.
void RunScenarioWorker(const std::string& name, const std::string& scratch_dir,
                       const ScenarioServiceOptions& options);

}  // namespace wadc::scenario_worker
