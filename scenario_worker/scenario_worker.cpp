// The worker's side of the scenario-run service (scenario_run_service.hpp).
#include <spdlog/spdlog.h>

#include <deque>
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
using comm::StopRequested;

class ScenarioWorker {
 public:
  ScenarioWorker(const std::string& name, const std::string& scratch_dir,
                 const ScenarioServiceOptions& options)
      : name_(name),
        scratch_(scratch_dir),
        options_(options),
        dds_(name, options.domain_id, options.profile_files,
             {options.security_dir, process::ScenarioWorkerIdentity(name)}, kScenarioTopics) {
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

  // The requests addressed to this worker, in the order they came, each once its case has
  // (the case and the requests come on topics of their own, in no set order).
  void Serve() {
    long served = 0;
    std::deque<msg::ScenarioRunRequest> waiting;
    while (!StopRequested() && !SweepGone()) {
      dds_.waiter.Wait(kPoll);
      for (const msg::SweepCase& c : dds_.setup.Take()) KeepCase(c);
      for (msg::ScenarioRunRequest& r : dds_.requests.Take()) {
        if (r.worker() == name_) waiting.push_back(std::move(r));
      }
      while (!waiting.empty() && case_files_.count(waiting.front().case_id()) > 0) {
        const msg::ScenarioRunRequest& r = waiting.front();
        msg::ScenarioRunResult result = Answer(r, case_files_.at(r.case_id()));
        dds_.results.Write(result);
        spdlog::info("{}: run {} ({}) in {:.2f} s{}", name_, r.request(), r.label(),
                     result.wall_s(), result.error().empty() ? "" : ": " + result.error());
        waiting.pop_front();
        ++served;
      }
    }
    spdlog::info("{}: served {} runs", name_, served);
  }

  // A case of the sweep's, written once under scratch_ for the runs that name it.
  void KeepCase(const msg::SweepCase& c) {
    const std::string file = (scratch_ / fmt::format("case-{}.yaml", c.case_id())).string();
    WriteFileAtomically(file, c.case_yaml());
    case_files_[c.case_id()] = file;
  }

  // What the sweep would have done in-process, errors included: an error of one run is that
  // run's answer (the sweep stops on it as it would in-process), not the worker's end.
  msg::ScenarioRunResult Answer(const msg::ScenarioRunRequest& r, const std::string& case_file) {
    try {
      const fs::path file = scratch_ / "scenario.yaml";
      WriteFileAtomically(file.string(), WithCase(r.scenario_yaml(), case_file));
      return ResultOf(
          r, name_,
          RunDesign(LoadScenario(file.string()), DesignOf(r), r.r(), r.watched_generator()));
    } catch (const InputError& e) {
      return FailureOf(r, name_, e.what(), true);
    } catch (const std::exception& e) {
      return FailureOf(r, name_, e.what(), false);
    }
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
  std::map<std::uint32_t, std::string> case_files_;  // the sweep's cases under scratch_, by number
  bool sweep_seen_ = false;
};

}  // namespace

void RunScenarioWorker(const std::string& name, const std::string& scratch_dir,
                       const ScenarioServiceOptions& options) {
  ScenarioWorker(name, scratch_dir, options).Run();
}

}  // namespace wadc::scenario_worker
