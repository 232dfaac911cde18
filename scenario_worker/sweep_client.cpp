// The sweep's side of the scenario-run service (scenario_run_service.hpp).
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <deque>
#include <map>
#include <set>

#include "comm/comm_error.hpp"
#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"
#include "core/error.hpp"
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

// A worker with requests under way that has answered nothing for this long is taken for
// gone, and its requests go to the others. A run takes well under a second here (20 s of
// the 6th-order plant); one taken for gone by mistake serves again when it answers.
constexpr double kSilenceBeforeReassignS = 5.0;

constexpr const char* kSweepName = "sweep";

}  // namespace

class SweepOverDds::Client {
 public:
  explicit Client(const ScenarioServiceOptions& options)
      : options_(options),
        participant_(kSweepName, options.domain_id, options.profile_files, nullptr,
                     {options.security_dir}),
        requests_(participant_, topic::kRunRequest, topic::kRunRequest),
        results_(participant_, topic::kRunResult, topic::kRunResult),
        statuses_(participant_, topic::kStatus, topic::kStatus) {
    waiter_.Attach(results_);
    waiter_.Attach(statuses_);
    WaitForWorkers();
  }

  void RunAll(const std::vector<SweepRun>& runs, double r, int watched_generator, const RunDone& done) {
    std::deque<int> queue(runs.size());
    for (int n = 0; n < static_cast<int>(runs.size()); ++n) queue[n] = n;
    pending_.clear();
    auto progress = Clock::now();
    while (!queue.empty() || !pending_.empty()) {
      if (StopRequested()) throw std::runtime_error("sweep: stopped by a signal");
      Send(queue, runs, r, watched_generator);
      waiter_.Wait(kPoll);
      if (TakeResults(done)) progress = Clock::now();
      TakeStatuses(queue);
      DropSilent(queue);
      if (SecondsSince(progress) > options_.result_timeout_s) ThrowSilent();
    }
  }

 private:
  struct UnderWay {
    int run;
    msg::ScenarioRunRequest request;
  };
  struct Worker {
    int under_way = 0;
    Clock::time_point heard;  // its last result, or when it got work while it had none
  };

  // Until `workers` scenario workers are ready and matched on both topics (AdmitJoining).
  void WaitForWorkers() {
    const auto t0 = Clock::now();
    spdlog::info("sweep: waiting for {} scenario worker(s) on domain {}", options_.workers, options_.domain_id);
    std::deque<int> none;
    while (static_cast<int>(workers_.size()) < options_.workers) {
      if (StopRequested()) throw std::runtime_error("sweep: stopped by a signal");
      if (SecondsSince(t0) > options_.startup_timeout_s) {
        throw comm::CommunicationError(fmt::format(
            "sweep: {} of {} scenario workers ready after {} s (start them with `scenario_worker --name "
            "NAME --domain {}`)", workers_.size(), options_.workers, options_.startup_timeout_s, options_.domain_id));
      }
      waiter_.Wait(kPoll);
      TakeStatuses(none);
    }
    spdlog::info("sweep: scenario workers {}", fmt::join(Names(), ", "));
  }

  // Tops every worker up to its share of requests under way, the queue's first runs first.
  void Send(std::deque<int>& queue, const std::vector<SweepRun>& runs, double r, int watched_generator) {
    for (auto& [name, w] : workers_) {
      while (w.under_way < kUnderWayPerWorker && !queue.empty()) {
        const int n = queue.front();
        queue.pop_front();
        msg::ScenarioRunRequest m = RequestOf(runs[n], ReadText(runs[n].scenario_file),
                                              CaseText(runs[n].scenario_file), r, watched_generator);
        m.request(next_request_++);
        m.worker(name);
        requests_.Write(m);
        if (w.under_way++ == 0) w.heard = Clock::now();
        pending_.emplace(m.request(), UnderWay{n, std::move(m)});
      }
    }
  }

  // The results that came; true when one was new. A run's error stops the sweep as it would
  // in-process.
  bool TakeResults(const RunDone& done) {
    bool any = false;
    for (const msg::ScenarioRunResult& result : results_.Take()) {
      Readmit(result.worker());
      const auto it = pending_.find(result.request());
      if (it == pending_.end()) continue;  // an earlier sweep's, or a resent run answered twice
      if (!result.error().empty()) ThrowRunError(result, it->second.request);
      const auto w = workers_.find(it->second.request.worker());
      if (w != workers_.end()) --w->second.under_way;
      if (const auto from = workers_.find(result.worker()); from != workers_.end()) from->second.heard = Clock::now();
      done(it->second.run, MeasuresOf(result));
      pending_.erase(it);
      any = true;
    }
    return any;
  }

  [[noreturn]] static void ThrowRunError(const msg::ScenarioRunResult& result, const msg::ScenarioRunRequest& r) {
    const std::string what = result.worker() + ": " + r.label() + ": " + result.error();
    if (result.input_error()) throw InputError(what);
    throw SolverError(what);
  }

  // Workers that say they are ready join (once both topics have matched them); those that
  // say they stopped or failed leave, their runs back in the queue for the others (a run's
  // own error comes as its result, not as a worker's failure). Others on the domain (a run's
  // agents, a trainer's workers) are not the sweep's business, but are taken all the same,
  // or the waiter would wake at once for every sample left.
  void TakeStatuses(std::deque<int>& queue) {
    for (const msg::AgentStatus& st : statuses_.Take()) {
      if (st.role() != msg::kRoleScenarioWorker) continue;
      const bool ours = workers_.count(st.agent()) > 0;
      if (st.state() == msg::kAgentReady && !ours) joining_.insert(st.agent());
      if (st.state() != msg::kAgentReady) joining_.erase(st.agent());
      if (st.state() == msg::kAgentDone && ours) Drop(st.agent(), "left", queue);
      if (st.state() == msg::kAgentFailed && ours) Drop(st.agent(), "failed: " + st.message(), queue);
    }
    AdmitJoining();
  }

  // Requests to a worker whose reader the sweep's writer has not matched yet would be lost:
  // a joiner waits for one more match on both topics than there are workers.
  void AdmitJoining() {
    const auto serving = static_cast<int>(workers_.size());
    if (joining_.empty() || requests_.matched() <= serving || results_.matched() <= serving) return;
    const std::string name = *joining_.begin();
    joining_.erase(joining_.begin());
    dropped_.erase(name);
    workers_[name].heard = Clock::now();
    spdlog::info("sweep: scenario worker {} joins", name);
  }

  // A worker taken for gone that answers after all serves again.
  void Readmit(const std::string& name) {
    if (dropped_.erase(name) == 0) return;
    workers_[name].heard = Clock::now();
    spdlog::info("sweep: scenario worker {} answers again", name);
  }

  // Workers silent with runs under way, while another is left to take them.
  void DropSilent(std::deque<int>& queue) {
    std::vector<std::string> silent;
    for (const auto& [name, w] : workers_) {
      if (w.under_way > 0 && SecondsSince(w.heard) > kSilenceBeforeReassignS) silent.push_back(name);
    }
    for (const std::string& name : silent) {
      if (workers_.size() > 1) Drop(name, "went silent", queue);
    }
  }

  // The worker's runs under way back to the front of the queue, in run order.
  void Drop(const std::string& name, const std::string& how, std::deque<int>& queue) {
    workers_.erase(name);
    dropped_.insert(name);
    std::vector<int> back;
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (it->second.request.worker() != name) {
        ++it;
        continue;
      }
      back.push_back(it->second.run);
      it = pending_.erase(it);
    }
    std::sort(back.begin(), back.end());
    queue.insert(queue.begin(), back.begin(), back.end());
    if (workers_.empty()) {
      throw comm::CommunicationError(fmt::format("sweep: no scenario worker left ({} {})", name, how));
    }
    spdlog::warn("sweep: scenario worker {} {}; its {} run(s) under way go to {}", name, how, back.size(),
                 fmt::join(Names(), ", "));
  }

  [[noreturn]] void ThrowSilent() const {
    throw comm::CommunicationError(fmt::format("sweep: {} run(s) unanswered for {} s by scenario worker(s) {}",
                                               pending_.size(), options_.result_timeout_s, fmt::join(Names(), ", ")));
  }

  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& [name, w] : workers_) names.push_back(name);
    return names;
  }

  // The case text of a scenario file, read once per case file.
  const std::string& CaseText(const std::string& scenario_file) {
    const std::string file = CaseFileOf(scenario_file);
    auto it = case_texts_.find(file);
    if (it == case_texts_.end()) it = case_texts_.emplace(file, ReadText(file)).first;
    return it->second;
  }

  ScenarioServiceOptions options_;
  comm::Participant participant_;
  comm::RunRequestWriter requests_;
  comm::RunResultReader results_;
  comm::StatusReader statuses_;
  comm::DataWaiter waiter_;
  std::map<std::string, Worker> workers_;  // serving, by name
  std::set<std::string> dropped_;          // taken for gone
  std::set<std::string> joining_;          // ready, not yet matched
  std::map<std::uint64_t, UnderWay> pending_;  // by request number
  std::uint64_t next_request_ = 0;
  std::map<std::string, std::string> case_texts_;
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
