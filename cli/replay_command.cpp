// wadc replay RUN.db3 --domain D [--rate R | --lockstep]: stands in for grid_sim towards a
// run's agents with what a recording holds (docs/record-replay.md): the clock's phases, the
// recorded policy rows, then each recorded measurement (and with --pmu the recorded PMU
// frames) as it was sent, byte for byte. The agents' commands are compared with the
// recorded ones, bit for bit; in lockstep each step waits for them as grid_sim does.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.hpp"
#include "cli/recording.hpp"
#include "comm/endpoints.hpp"
#include "comm/raw_samples.hpp"
#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"
#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/stopwatch.hpp"

namespace wadc::cli {
namespace {

namespace topic = comm::topic;

struct ReplayRequest {
  std::string recording;
  int domain = 0;
  double rate = 1.0;  // recorded time per wall time
  bool lockstep = false;
  bool pmu = false;
  bool no_agents = false;           // waits for any reader of what it replays, not for the agents
  double deadline_s = 2.0;          // lockstep: how long a step waits for its commands
  double startup_timeout_s = 30.0;  // for the agents to be ready
  std::string report;               // JSON of the comparison; empty: none
};

// A control node's command of one step, as a command topic carries it.
struct CommandKey {
  std::string topic;
  int node = 0;
  long step = 0;
  bool operator<(const CommandKey& o) const {
    return std::tie(topic, node, step) < std::tie(o.topic, o.node, o.step);
  }
};

// What the recording holds for a replay.
struct ReplayInput {
  std::vector<RecordedMessage> policy;
  std::vector<RecordedMessage> stream;  // measurements (and PMU frames), in recorded order
  std::map<int, std::string> names;     // topic id -> name
  std::map<CommandKey, double> commands;
  std::map<long, std::set<CommandKey>> commands_of_step;
  std::set<std::string> agents;  // the run agents that said ready
  std::set<std::string> command_topics;
  long measurements = 0;
};

template <class Message, class PubSubType>
Message Decoded(const Recording& r, const RecordedMessage& m) {
  Message decoded;
  if (!comm::DecodeAs<Message, PubSubType>(m.sample.cdr, &decoded)) {
    throw InputError(r.path() + ": a sample of " + r.topic(m.topic_id).name +
                     " that its type does not decode; expected a wadc recording");
  }
  return decoded;
}

void NoteCommands(const std::string& name, const msg::CommandFrame& f, ReplayInput* in) {
  const std::size_t n =
      std::min(f.control_node().size(), std::min(f.step().size(), f.value().size()));
  for (std::size_t k = 0; k < n; ++k) {
    const CommandKey key{name, f.control_node()[k], static_cast<long>(f.step()[k])};
    in->commands[key] = f.value()[k];
    in->commands_of_step[key.step].insert(key);
  }
}

ReplayInput ReadInput(const Recording& r, bool pmu) {
  ReplayInput in;
  for (const RecordedTopic& t : r.topics()) in.names[t.id] = t.name;
  r.ForEachMessage([&](const RecordedMessage& m) {
    const RecordedTopic& t = r.topic(m.topic_id);
    if (t.name == topic::kPolicy) in.policy.push_back(m);
    if (t.name == topic::kMeasurement) {
      in.stream.push_back(m);
      ++in.measurements;
    }
    if (pmu && topic::IsPmu(t.name)) in.stream.push_back(m);
    if (t.type == "wadc::msg::CommandFrame") {
      in.command_topics.insert(t.name);
      NoteCommands(t.name, Decoded<msg::CommandFrame, msg::CommandFramePubSubType>(r, m), &in);
    }
    if (t.name == topic::kStatus) {
      const auto st = Decoded<msg::AgentStatus, msg::AgentStatusPubSubType>(r, m);
      if (st.role() == msg::kRoleRunAgent && st.state() == msg::kAgentReady)
        in.agents.insert(st.agent());
    }
  });
  if (in.measurements == 0) {
    throw InputError(r.path() + ": no sample of " + std::string(topic::kMeasurement) +
                     "; expected the recording of a run");
  }
  return in;
}

// How the agents' commands compare with the recorded ones.
struct Comparison {
  long equal = 0;  // the same bits
  long differ = 0;
  long unrecorded = 0;  // a command the recording has none for
  long missing = 0;     // a recorded command no agent sent
  nlohmann::json first_differences = nlohmann::json::array();
};

class Replay {
 public:
  Replay(const ReplayRequest& r, const Recording& recording)
      : request_(r),
        in_(ReadInput(recording, r.pmu)),
        participant_(
            "replay", r.domain,
            {comm::ProfileFileOr("", "participant-loopback.xml"),
             comm::ProfileFileOr("", "topics.xml"), comm::ProfileFileOr("", "wams-ideal.xml")}),
        clock_(participant_, topic::kClock, topic::kClock),
        status_(participant_, topic::kStatus, topic::kStatus) {
    for (const RecordedTopic& t : recording.topics()) {
      const bool replayed = t.name == topic::kPolicy || t.name == topic::kMeasurement ||
                            (r.pmu && topic::IsPmu(t.name));
      if (replayed)
        writers_[t.id] = std::make_unique<comm::RawWriter>(participant_, t.name, t.type);
    }
    for (const std::string& name : in_.command_topics) {
      auto& reader = commands_[name];
      reader = std::make_unique<comm::CommandReader>(participant_, name, topic::kCommand);
      waiter_.Attach(*reader);
    }
    waiter_.Attach(status_);
  }

  void Run() {
    Announce(msg::kRunStarting, -1, "");
    for (const RecordedMessage& m : in_.policy) writers_.at(m.topic_id)->Write(m.sample.cdr);
    WaitUntilReady();
    Announce(msg::kRunRunning, 0, "");
    const auto started = SteadyClock::now();
    const std::int64_t first_ns = in_.stream.front().sample.reception_time_ns;
    long step = -1;
    for (const RecordedMessage& m : in_.stream) {
      if (comm::StopRequested()) break;
      const bool measurement = in_.names.at(m.topic_id) == topic::kMeasurement;
      if (measurement && request_.lockstep && step >= 0) AwaitCommands(step);
      if (!request_.lockstep) Pace(started, 1e-9 * (m.sample.reception_time_ns - first_ns));
      writers_.at(m.topic_id)->Write(m.sample.cdr);
      if (measurement) step = MeasurementStep(m);
      TakeCommands();
    }
    if (request_.lockstep && step >= 0) AwaitCommands(step);
    // The last samples reach their readers before the replay's participant goes.
    for (const auto& [id, w] : writers_) w->AwaitDelivery(comm::kLastStatusTimeout);
    Announce(msg::kRunFinished, step + 1, "the replay's measurements ended");
    AwaitAgentsDone();
    for (const auto& [key, value] : in_.commands) compared_.missing += received_.count(key) == 0;
  }

  nlohmann::json Json() const {
    return {{"recording", request_.recording},
            {"mode", request_.lockstep ? "lockstep" : "rate"},
            {"measurements", in_.measurements},
            {"recorded_commands", in_.commands.size()},
            {"equal", compared_.equal},
            {"differ", compared_.differ},
            {"unrecorded", compared_.unrecorded},
            {"missing", compared_.missing},
            {"first_differences", compared_.first_differences}};
  }

 private:
  void Announce(msg::RunPhase phase, long step, const std::string& reason) {
    msg::SimClock c;
    c.phase(phase);
    c.step(step);
    c.reason(reason);
    clock_.Write(c);
  }

  long MeasurementStep(const RecordedMessage& m) const {
    msg::PlantMeasurement decoded;
    comm::DecodeAs<msg::PlantMeasurement, msg::PlantMeasurementPubSubType>(m.sample.cdr, &decoded);
    return static_cast<long>(decoded.step());
  }

  void Pace(SteadyClock::time_point started, double at_s) const {
    const auto due = started + std::chrono::duration_cast<SteadyClock::duration>(
                                   std::chrono::duration<double>(at_s / request_.rate));
    std::this_thread::sleep_until(due);
  }

  // The recorded agents ready and the replayed endpoints matched, or InputError.
  void WaitUntilReady() {
    const auto started = SteadyClock::now();
    std::set<std::string> ready;
    while (true) {
      for (const msg::AgentStatus& st : status_.Take()) {
        if (st.state() == msg::kAgentReady) ready.insert(st.agent());
      }
      if (request_.no_agents ? EveryWriterMatched() : AgentsMatched(ready)) return;
      const bool late = SecondsSince(started) > request_.startup_timeout_s;
      if (request_.no_agents && late) {
        spdlog::warn("replay: not every replayed topic has a reader after {} s: replaying anyway",
                     request_.startup_timeout_s);
        return;
      }
      if (comm::StopRequested() || late) {
        Announce(msg::kRunAborted, -1, "the replay's agents were not ready");
        throw InputError(fmt::format(
            "replay: {} of the recorded agents ({}) ready within {} s on domain {}", ready.size(),
            fmt::join(in_.agents, ", "), request_.startup_timeout_s, request_.domain));
      }
      waiter_.Wait(std::chrono::milliseconds(100));
    }
  }

  bool AgentsMatched(const std::set<std::string>& ready) const {
    bool matched = std::includes(ready.begin(), ready.end(), in_.agents.begin(), in_.agents.end());
    for (const auto& [id, w] : writers_) matched = matched && w->matched() >= 1;
    for (const auto& [name, r] : commands_) matched = matched && r->matched() >= 1;
    return matched;
  }

  bool EveryWriterMatched() const {
    return std::all_of(writers_.begin(), writers_.end(),
                       [](const auto& w) { return w.second->matched() >= 1; });
  }

  // Lockstep: every command the recording has for `step`, or the deadline.
  void AwaitCommands(long step) {
    const auto started = SteadyClock::now();
    const auto found = in_.commands_of_step.find(step);
    if (found == in_.commands_of_step.end()) return;
    const auto complete = [&] {
      return std::all_of(found->second.begin(), found->second.end(),
                         [&](const CommandKey& k) { return received_.count(k) > 0; });
    };
    while (!complete() && !comm::StopRequested()) {
      const double left_s = request_.deadline_s - SecondsSince(started);
      if (left_s <= 0) {
        spdlog::warn("replay: step {}: not every recorded command came within {} s", step,
                     request_.deadline_s);
        return;
      }
      waiter_.Wait(std::chrono::microseconds(static_cast<long>(left_s * 1e6) + 1));
      TakeCommands();
    }
  }

  void TakeCommands() {
    for (auto& [name, reader] : commands_) {
      for (const msg::CommandFrame& f : reader->Take()) Compare(name, f);
    }
  }

  void Compare(const std::string& name, const msg::CommandFrame& f) {
    const std::size_t n =
        std::min(f.control_node().size(), std::min(f.step().size(), f.value().size()));
    for (std::size_t k = 0; k < n; ++k) {
      const CommandKey key{name, f.control_node()[k], static_cast<long>(f.step()[k])};
      received_.insert(key);
      const auto recorded = in_.commands.find(key);
      if (recorded == in_.commands.end()) {
        ++compared_.unrecorded;
        continue;
      }
      const double value = f.value()[k];
      if (std::memcmp(&value, &recorded->second, sizeof value) == 0) {
        ++compared_.equal;
        continue;
      }
      ++compared_.differ;
      if (compared_.first_differences.size() < 10) {
        compared_.first_differences.push_back({{"topic", name},
                                               {"node", key.node},
                                               {"step", key.step},
                                               {"recorded", recorded->second},
                                               {"replayed", value}});
      }
    }
  }

  void AwaitAgentsDone() {
    const auto started = SteadyClock::now();
    std::set<std::string> done;
    while (!request_.no_agents && done.size() < in_.agents.size() && SecondsSince(started) < 5.0 &&
           !comm::StopRequested()) {
      for (const msg::AgentStatus& st : status_.Take()) {
        if (st.state() != msg::kAgentReady) done.insert(st.agent());
      }
      TakeCommands();
      waiter_.Wait(std::chrono::milliseconds(50));
    }
  }

  ReplayRequest request_;
  ReplayInput in_;
  comm::Participant participant_;
  comm::ClockWriter clock_;
  comm::StatusReader status_;
  std::map<int, std::unique_ptr<comm::RawWriter>> writers_;  // by recorded topic id
  std::map<std::string, std::unique_ptr<comm::CommandReader>> commands_;
  comm::DataWaiter waiter_;
  std::set<CommandKey> received_;
  Comparison compared_;
};

}  // namespace

void AddReplayCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "replay", "publish a recording's measurements to a run's agents in grid_sim's stead");
  static ReplayRequest request;
  cmd->add_option("recording", request.recording, "RUN.db3 of `wadc record`")->required();
  cmd->add_option("--domain", request.domain, "DDS domain id")
      ->required()
      ->check(CLI::Range(0, 232));
  auto* rate = cmd->add_option("--rate", request.rate,
                               "recorded seconds per wall second (default 1: as recorded)")
                   ->check(CLI::PositiveNumber);
  cmd->add_flag("--lockstep", request.lockstep,
                "each step waits for the recorded commands of the step, as grid_sim does")
      ->excludes(rate);
  cmd->add_flag("--pmu", request.pmu,
                "also publish the recorded PMU frames (for readers with no area agent to "
                "make them)");
  cmd->add_flag("--no-agents", request.no_agents,
                "start once every replayed topic has a reader (or after --startup-timeout), "
                "without waiting for the recorded agents (e.g. a pmu_gateway fed with --pmu)");
  cmd->add_option("--deadline", request.deadline_s,
                  "lockstep: seconds a step waits for its commands (default 2)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--startup-timeout", request.startup_timeout_s,
                  "seconds to wait for the recorded agents to be ready (default 30)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--report", request.report, "write the commands' comparison here (JSON)");
  cmd->callback([] {
    comm::InstallStopHandlers();
    const Recording recording(request.recording);
    Replay replay(request, recording);
    replay.Run();
    const nlohmann::json summary = replay.Json();
    if (!request.report.empty()) WriteFileAtomically(request.report, summary.dump(2) + "\n");
    fmt::print(
        "replay: {} measurements; commands: {} equal the recorded bit for bit, {} "
        "differ, {} not recorded, {} recorded not sent\n",
        summary["measurements"].get<long>(), summary["equal"].get<long>(),
        summary["differ"].get<long>(), summary["unrecorded"].get<long>(),
        summary["missing"].get<long>());
  });
}

}  // namespace wadc::cli
