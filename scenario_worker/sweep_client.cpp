// The sweep's side of the scenario-run service (scenario_run_service.hpp).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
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

// The pool's view of the endpoints: a sweep's runs out as requests, their measures back to
// the sweep as each comes.
class SweepOverDds::Client final : public process::WorkerLink {
 public:
  explicit Client(const ScenarioServiceOptions& options)
      : dds_(kSweepName, options.domain_id, options.profile_files, {options.security_dir},
             kScenarioTopics),
        pool_(PoolOptionsOf(options)) {
    spdlog::info("sweep: waiting for {} scenario worker(s) on domain {}", options.workers,
                 options.domain_id);
    pool_.AwaitWorkers(*this);
  }

  void RunAll(const std::vector<SweepRun>& runs, double r, int watched_generator,
              const RunDone& done) {
    std::vector<std::uint32_t> case_ids;
    for (const SweepRun& run : runs) case_ids.push_back(CaseIdOf(run.scenario_file));
    batch_ = Batch{&runs, std::move(case_ids), r, watched_generator, &done};
    pool_.Run(*this, runs.size());
  }

  void Send(std::uint64_t request, std::size_t job, const std::string& worker) override {
    const SweepRun& run = (*batch_.runs)[job];
    msg::ScenarioRunRequest m = RequestOf(run, ReadText(run.scenario_file), batch_.case_ids[job],
                                          batch_.r, batch_.watched_generator);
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

  int Matched() const override { return std::min(dds_.requests.matched(), dds_.results.matched()); }

 private:
  struct Batch {
    const std::vector<SweepRun>* runs = nullptr;
    std::vector<std::uint32_t> case_ids;  // per run
    double r = 0.0;
    int watched_generator = 0;
    const RunDone* done = nullptr;
  };

  // The number of a scenario file's case; its text goes out the first time. Every test set's
  // scenarios name the case from their own folder: one file by many paths.
  std::uint32_t CaseIdOf(const std::string& scenario_file) {
    const std::string file = std::filesystem::weakly_canonical(CaseFileOf(scenario_file)).string();
    const auto [it, added] = case_ids_.emplace(file, static_cast<std::uint32_t>(case_ids_.size()));
    if (added) {
      msg::SweepCase c;
      c.case_id(it->second);
      c.case_yaml(ReadText(file));
      dds_.setup.Write(c);
    }
    return it->second;
  }

  SweepEndpoints dds_;
  process::WorkerPool pool_;
  Batch batch_;
  std::map<std::string, std::uint32_t> case_ids_;  // by case file
};

std::vector<std::string> ScenarioServiceProfileFiles(const std::string& participant_file) {
  return {comm::ProfileFileOr(participant_file, "participant-loopback.xml"),
          comm::ProfileFileOr("", "topics.xml")};
}

SweepOverDds::SweepOverDds(const ScenarioServiceOptions& options)
    : client_(std::make_unique<Client>(options)) {}
SweepOverDds::~SweepOverDds() = default;

RunsFn SweepOverDds::Runs() {
  Client* client = client_.get();
  return [client](const std::vector<SweepRun>& runs, double r, int watched_generator,
                  const RunDone& done) { client->RunAll(runs, r, watched_generator, done); };
}

}  // namespace wadc::scenario_worker
