// The sweep's side of the scenario-run service (scenario_run_service.hpp).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>

#include "comm/comm_error.hpp"
#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"
#include "core/error.hpp"
#include "process/worker_pool.hpp"
#include "process/worker_status.hpp"
#include "scenario_worker/run_wire.hpp"
#include "scenario_worker/scenario_run_service.hpp"

namespace wadc::scenario_worker {

namespace topic = comm::topic;
using comm::StopRequested;

namespace {

// Requests under way per worker: one running, one waiting behind it so that the worker never
// idles for a round trip. More would only pile up in front of a slow worker, and be the ones
// to resend when it dies.
constexpr int kUnderWayPerWorker = 2;

constexpr const char* kSweepName = "sweep";

// A run takes well under a second here (20 s of the 6th-order plant), so the pool's
// silence before it reassigns is many runs long.
process::WorkerPoolOptions PoolOptionsOf(const ScenarioServiceOptions& o) {
  process::WorkerPoolOptions pool;
  pool.client = kSweepName;
  pool.kind = "scenario worker";
  pool.how_to_start =
      fmt::format("start them with `scenario_worker --name NAME --domain {}`", o.domain_id);
  pool.workers = o.workers;
  pool.under_way_per_worker = kUnderWayPerWorker;
  pool.startup_timeout_s = o.startup_timeout_s;
  pool.result_timeout_s = o.result_timeout_s;
  return pool;
}

[[noreturn]] void ThrowRunError(const msg::ScenarioRunResult& result, const std::string& label) {
  const std::string what = result.worker() + ": " + label + ": " + result.error();
  if (result.input_error()) throw InputError(what);
  throw SolverError(what);
}

}  // namespace

struct SweepEndpoints {
  explicit SweepEndpoints(const ScenarioServiceOptions& o)
      : participant(kSweepName, o.domain_id, o.profile_files, nullptr, {o.security_dir}),
        requests(participant, topic::kRunRequest, topic::kRunRequest),
        results(participant, topic::kRunResult, topic::kRunResult),
        status(participant, topic::kStatus, topic::kStatus) {
    waiter.Attach(results);
    waiter.Attach(status);
  }
  comm::Participant participant;
  comm::RunRequestWriter requests;
  comm::RunResultReader results;
  comm::StatusReader status;
  comm::DataWaiter waiter;
};

// The pool's view of the endpoints: a sweep's runs out as requests, their measures back to
// the sweep as each comes.
class SweepOverDds::Client final : public process::WorkerLink {
 public:
  explicit Client(const ScenarioServiceOptions& options)
      : dds_(options), pool_(PoolOptionsOf(options)) {
    spdlog::info("sweep: waiting for {} scenario worker(s) on domain {}", options.workers,
                 options.domain_id);
    pool_.AwaitWorkers(*this);
  }

  void RunAll(const std::vector<SweepRun>& runs, double r, int watched_generator,
              const RunDone& done) {
    batch_ = Batch{&runs, r, watched_generator, &done};
    pool_.Run(*this, runs.size());
  }

  void Send(std::uint64_t request, std::size_t job, const std::string& worker) override {
    const SweepRun& run = (*batch_.runs)[job];
    msg::ScenarioRunRequest m = RequestOf(run, ReadText(run.scenario_file),
                                          CaseText(run.scenario_file), batch_.r,
                                          batch_.watched_generator);
    m.request(request);
    m.worker(worker);
    dds_.requests.Write(m);
  }

  // A run's error stops the sweep as it would in-process. Statuses of others on the domain
  // (a run's agents, a trainer's workers) are not the sweep's business, but are taken all
  // the same, or the waiter would wake at once for every sample left.
  void Poll(process::WorkerPool& pool) override {
    if (StopRequested()) throw std::runtime_error("sweep: stopped by a signal");
    dds_.waiter.Wait(kPoll);
    for (const msg::ScenarioRunResult& result : dds_.results.Take()) {
      const auto job = pool.Answered(result.request(), result.worker());
      if (!job) continue;
      if (!result.error().empty()) ThrowRunError(result, (*batch_.runs)[*job].label);
      (*batch_.done)(static_cast<int>(*job), MeasuresOf(result));
    }
    for (const msg::AgentStatus& st : dds_.status.Take()) {
      if (st.role() == msg::kRoleScenarioWorker) {
        pool.Said(st.agent(), process::SaysOf(st.state()), st.message());
      }
    }
  }

  int Matched() const override {
    return std::min(dds_.requests.matched(), dds_.results.matched());
  }

 private:
  struct Batch {
    const std::vector<SweepRun>* runs = nullptr;
    double r = 0.0;
    int watched_generator = 0;
    const RunDone* done = nullptr;
  };

  // The case text of a scenario file, read once per case file.
  const std::string& CaseText(const std::string& scenario_file) {
    const std::string file = CaseFileOf(scenario_file);
    auto it = case_texts_.find(file);
    if (it == case_texts_.end()) it = case_texts_.emplace(file, ReadText(file)).first;
    return it->second;
  }

  SweepEndpoints dds_;
  process::WorkerPool pool_;
  Batch batch_;
  std::map<std::string, std::string> case_texts_;  // by case file
};

std::vector<std::string> ScenarioServiceProfileFiles(const std::string& participant_file) {
  return {comm::ProfileFileOr(participant_file, "participant-loopback.xml"), comm::ProfileFileOr("", "topics.xml")};
}

SweepOverDds::SweepOverDds(const ScenarioServiceOptions& options) : client_(std::make_unique<Client>(options)) {}
SweepOverDds::~SweepOverDds() = default;

RunsFn SweepOverDds::Runs() {
  Client* client = client_.get();
  return [client](const std::vector<SweepRun>& runs, double r, int watched_generator, const RunDone& done) {
    client->RunAll(runs, r, watched_generator, done);
  };
}

}  // namespace wadc::scenario_worker
