// The worker's side of the scenario-run service (scenario_run_service.hpp).
#include <spdlog/spdlog.h>

#include <filesystem>
#include <map>

#include "comm/comm_error.hpp"
#include "comm/stop_signal.hpp"
#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "process/permissions.hpp"
#include "scenario_worker/run_wire.hpp"
#include "scenario_worker/scenario_run_service.hpp"

namespace wadc::scenario_worker {
namespace {

namespace fs = std::filesystem;
namespace topic = comm::topic;
using comm::StopRequested;

// A worker reads no statuses: with a status reader of its own, its status writer would
// match that reader, and a last status would count as delivered before the sweep had it.
struct WorkerEndpoints {
  WorkerEndpoints(const std::string& name, const ScenarioServiceOptions& o)
      : participant(name, o.domain_id, o.profile_files, nullptr,
                    {o.security_dir, process::ScenarioWorkerIdentity(name)}),
        requests(participant, topic::kRunRequest, topic::kRunRequest),
        results(participant, topic::kRunResult, topic::kRunResult),
        status(participant, topic::kStatus, topic::kStatus) {
    waiter.Attach(requests);
  }
  comm::Participant participant;
  comm::RunRequestReader requests;
  comm::RunResultWriter results;
  comm::StatusWriter status;
  comm::DataWaiter waiter;
};

class ScenarioWorker {
 public:
  ScenarioWorker(const std::string& name, const std::string& scratch_dir, const ScenarioServiceOptions& options)
      : name_(name), scratch_(scratch_dir), options_(options), dds_(name, options) {
    fs::create_directories(scratch_);
  }

  // Stopped or failed while the sweep still counts on it, the worker says so: the sweep gives
  // its runs to the others at once, rather than after a silence.
  void Run() {
    try {
      Say(msg::kAgentReady, "");
      AwaitSweep();
      if (StopRequested()) return;
      spdlog::info("{}: serving scenario runs", name_);
      Serve();
      if (StopRequested() && !SweepGone()) SayLast(msg::kAgentDone, "stopped by a signal");
    } catch (const std::exception& e) {
      SayLast(msg::kAgentFailed, e.what());
      throw;
    }
  }

 private:
  void Say(msg::AgentState state, const std::string& message) {
    msg::AgentStatus st;
    st.agent(name_), st.role(msg::kRoleScenarioWorker), st.state(state), st.message(message);
    dds_.status.Write(st);
  }

  void SayLast(msg::AgentState state, const std::string& message) {
    Say(state, message);
    dds_.status.AwaitDelivery(comm::kLastStatusTimeout);
  }

  // Until a sweep's request writer matches ours.
  void AwaitSweep() {
    const auto t0 = Clock::now();
    while (!StopRequested() && dds_.requests.matched() == 0) {
      if (SecondsSince(t0) > options_.startup_timeout_s) {
        throw comm::CommunicationError(fmt::format("{}: no sweep on domain {} after {} s", name_,
                                                   options_.domain_id, options_.startup_timeout_s));
      }
      dds_.waiter.Wait(kPoll);
    }
  }

  void Serve() {
    long served = 0;
    while (!StopRequested() && !SweepGone()) {
      dds_.waiter.Wait(kPoll);
      for (const msg::ScenarioRunRequest& r : dds_.requests.Take()) {
        if (r.worker() != name_) continue;
        msg::ScenarioRunResult result = Answer(r);
        dds_.results.Write(result);
        spdlog::info("{}: run {} ({}) in {:.2f} s{}", name_, r.request(), r.label(), result.wall_s(),
                     result.error().empty() ? "" : ": " + result.error());
        ++served;
      }
    }
    spdlog::info("{}: served {} runs", name_, served);
  }

  // What the sweep would have done in-process, errors included: an error of one run is that
  // run's answer (the sweep stops on it as it would in-process), not the worker's end.
  msg::ScenarioRunResult Answer(const msg::ScenarioRunRequest& r) {
    try {
      const fs::path file = scratch_ / "scenario.yaml";
      WriteFileAtomically(file.string(), WithCase(r.scenario_yaml(), CaseFile(r.case_yaml())));
      return ResultOf(r, name_, RunDesign(LoadScenario(file.string()), DesignOf(r), r.r(), r.watched_generator()));
    } catch (const InputError& e) {
      return FailureOf(r, name_, e.what(), true);
    } catch (const std::exception& e) {
      return FailureOf(r, name_, e.what(), false);
    }
  }

  // The case of a request, written once per text (a sweep names one case, or a few).
  std::string CaseFile(const std::string& text) {
    const auto [it, added] = cases_.emplace(text, (scratch_ / fmt::format("case-{}.yaml", cases_.size())).string());
    if (added) WriteFileAtomically(it->second, text);
    return it->second;
  }

  // The sweep's participant left (its request writer unmatched).
  bool SweepGone() {
    if (dds_.requests.matched() > 0) sweep_seen_ = true;
    return sweep_seen_ && dds_.requests.matched() == 0;
  }

  std::string name_;
  fs::path scratch_;
  ScenarioServiceOptions options_;
  WorkerEndpoints dds_;
  std::map<std::string, std::string> cases_;  // case text -> its file under scratch_
  bool sweep_seen_ = false;
};

}  // namespace

void RunScenarioWorker(const std::string& name, const std::string& scratch_dir,
                       const ScenarioServiceOptions& options) {
  ScenarioWorker(name, scratch_dir, options).Run();
}

}  // namespace wadc::scenario_worker
