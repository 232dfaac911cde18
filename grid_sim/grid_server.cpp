#include "grid_sim/grid_server.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <thread>

#include "comm/comm_error.hpp"
#include "comm/endpoints.hpp"
#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"
#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/percentile.hpp"
#include "core/simulation/simulation.hpp"
#include "core/stopwatch.hpp"
#include "process/payload_checks.hpp"
#include "process/roles.hpp"
#include "process/run_report.hpp"
#include "process/step_profile.hpp"

namespace wadc::grid_sim {
namespace {

using comm::ClockWriter;
using comm::CommandReader;
using comm::MeasurementWriter;
using comm::PolicyWriter;
using comm::StatusReader;
namespace topic = comm::topic;
using WallClock = SteadyClock;

// Progress (the run folder's progress file, the log, the pace in grid_sim.json) every so
// many steps.
constexpr long kProgressSteps = 100;

// A step's command that did not come in time: the fail-safe input was applied instead.
struct DeadlineMiss {
  long step;
  int node;
};

// Strict lockstep: a step whose commands kept the clock past command_deadline_s (a dead
// agent's restart, a starved process), and how long.
struct ClockHold {
  long step;
  double wall_s;
  std::string waited_for;  // the nodes still missing when the hold began
};

// The measurements a restarted agent is sent again run at most this many steps ahead of
// its commands: its reader keeps 8 (topics.xml, KEEP_LAST 8), and one it has not taken
// would be replaced.
constexpr long kReplayAheadSteps = 4;

// The stepping loop's phases, for the step profile (process/step_profile.hpp).
enum Phase { kOther, kWritingMeasurement, kWaitingForCommands, kTakingCommands, kPlant };

// One agent's commands or report, as grid_sim receives them (each agent writes topics of
// its own).
template <class Reader>
struct AgentSource {
  std::string agent;
  std::unique_ptr<Reader> reader;
};
using ReportSource = AgentSource<comm::ReportReader>;
// An agent's command topic and what grid_sim admits from it (the agent's control nodes).
struct CommandSource : AgentSource<CommandReader> {
  std::string topic;
  std::optional<process::CommandChecks> checks;
  long newest_step_heard = -1;  // of any frame that came, admitted or not
};

}  // namespace

class GridServer::Impl {
 public:
  Impl(const Scenario& s, std::string run_dir)
      : s_(s),
        run_dir_(std::move(run_dir)),
        k_(FullGain(s)),
        num_nodes_(static_cast<int>(k_.rows())),
        participant_("grid_sim", s.launch.domain_id, comm::RunProfileFiles(s), nullptr,
                     {s.launch.security_dir}),
        measurement_(participant_, topic::kMeasurement, topic::kMeasurement),
        clock_(participant_, topic::kClock, topic::kClock),
        policy_(participant_, topic::kPolicy, topic::kPolicy),
        status_(participant_, topic::kStatus, topic::kStatus),
        pending_(num_nodes_),
        present_(num_nodes_, true),
        u_(Eigen::VectorXd::Zero(num_nodes_)),
        profile_({"other", "writing the measurement", "waiting for commands", "taking commands",
                  "plant"}) {
    RequireWamsPattern(k_, s.grid, s.gain_file.empty() ? s.file : s.gain_file);
    if (!checks_on_) spdlog::warn("grid_sim: payload checks off (a test-only switch)");
    waiter_.Attach(status_);
    for (const process::AgentSpec& a : process::AllAgents(s)) {
      expected_agents_.insert(a.name);
      ReportSource& r = reports_.emplace_back();
      r.agent = a.name;
      r.reader = std::make_unique<comm::ReportReader>(participant_, topic::ReportOf(a.name),
                                                      topic::kReport);
      waiter_.Attach(*r.reader);
      if (a.control_nodes.empty()) continue;
      CommandSource& c = commands_.emplace_back();
      c.agent = a.name;
      c.topic = topic::CommandOf(a.name);
      c.reader = std::make_unique<CommandReader>(participant_, c.topic, topic::kCommand);
      c.checks.emplace(s, a, checks_on_);
      waiter_.Attach(*c.reader);
    }
  }

  void AwaitAgents() {
    Announce(msg::kRunStarting, -1, "");
    PublishPolicy();
    WaitUntilReady();
    timeline_["agents_ready"] = process::UnixSeconds();
  }

  void Run() {
    const std::unique_ptr<Plant> plant = MakePlant(s_, &traj_);
    traj_.steps.push_back(plant->outputs());
    const int steps = NumSteps(s_);
    const auto started = WallClock::now();
    const bool realtime = s_.launch.mode == LaunchOptions::TimeMode::kRealtime;
    Announce(msg::kRunRunning, 0, "");  // the steps themselves come with the measurement
    timeline_["steps_began"] = process::UnixSeconds();
    for (long t = 0; t < steps; ++t) {
      if (comm::StopRequested()) {
        traj_.failure = "stopped by a signal at step " + std::to_string(t);
        break;
      }
      profile_.BeginStep(t);
      step_ = t;
      profile_.Switch(kWritingMeasurement);
      PublishMeasurement(t, plant->outputs());
      if (realtime) {
        CollectFreshest(t, started + std::chrono::duration_cast<WallClock::duration>(
                                         std::chrono::duration<double>((t + 1) * s_.step_s)));
      } else if (s_.launch.strict()) {
        if (!CollectAllCommands(t)) break;
      } else {
        CollectCommands(t);
      }
      profile_.Switch(kOther);
      WatchLiveliness(t);
      profile_.Switch(kPlant);
      const bool advanced = AdvancePlant(*plant, u_, &traj_);
      profile_.Switch(kOther);
      if (!advanced) break;
      if ((t + 1) % kProgressSteps == 0) wall_s_at_progress_.push_back(SecondsSince(started));
      if ((t + 1) % kProgressSteps == 0 || t + 1 == steps) Progress(t + 1, steps);
    }
    wall_s_ = SecondsSince(started);
    timeline_["steps_ended"] = process::UnixSeconds();
  }

  void Finish() {
    Announce(msg::kRunFinished, static_cast<long>(traj_.inputs.size()),
             traj_.failure.empty() ? "horizon reached" : traj_.failure);
    WriteResults();
    WaitForAgentsDone();
    if (!traj_.failure.empty()) {
      throw SolverError("grid_sim: " + traj_.failure + " (results so far in " + run_dir_ + ")");
    }
  }

 private:
  void Announce(msg::RunPhase phase, long step, const std::string& reason) {
    msg::SimClock c;
    c.phase(phase);
    c.step(step);
    c.time_s(static_cast<double>(step) * s_.step_s);
    c.reason(reason);
    clock_.Write(c);
  }

  void PublishPolicy() {
    for (int l = 0; l < num_nodes_; ++l) {
      msg::Policy p;
      p.control_node(static_cast<int16_t>(l));
      p.version(1);
      const Eigen::RowVectorXd row = k_.row(l);  // K is column-major: copy the row out
      p.gain_row(std::vector<double>(row.data(), row.data() + row.size()));
      policy_.Write(p);
    }
  }

  void PublishMeasurement(long t, const PlantOutputs& o) {
    msg::PlantMeasurement m;
    m.step(t);
    m.time_s(o.time_s);
    m.wadc_state(
        std::vector<double>(o.wadc_state.data(), o.wadc_state.data() + o.wadc_state.size()));
    m.bus_frequency_hz(std::vector<double>(o.bus_frequency_hz.data(),
                                           o.bus_frequency_hz.data() + o.bus_frequency_hz.size()));
    measurement_.Write(m);
  }

  // Every agent said ready and every endpoint of a step is matched, or a clear error.
  void WaitUntilReady() {
    const auto started = WallClock::now();
    std::set<std::string> ready;
    while (true) {
      for (const msg::AgentStatus& st : status_.Take()) {
        if (st.state() == msg::kAgentReady) ready.insert(st.agent());
        if (st.state() == msg::kAgentFailed) Abort(st.agent() + " failed: " + st.message());
      }
      const bool agents = std::includes(ready.begin(), ready.end(), expected_agents_.begin(),
                                        expected_agents_.end());
      const bool commands =
          std::all_of(commands_.begin(), commands_.end(),
                      [](const CommandSource& c) { return c.reader->matched() >= 1; });
      // A recorded run (launch.record) waits for the recorder's reader too: its first
      // measurement is the recording's.
      const int readers = static_cast<int>(expected_agents_.size()) + (s_.launch.record ? 1 : 0);
      if (agents && measurement_.matched() >= readers && commands) {
        spdlog::info("grid_sim: {} agents ready after {:.2f} s", ready.size(),
                     SecondsSince(started));
        return;
      }
      if (SecondsSince(started) > s_.launch.startup_timeout_s) {
        std::string missing;
        for (const std::string& a : expected_agents_) {
          if (ready.count(a) == 0) missing += (missing.empty() ? "" : ", ") + a;
        }
        Abort("agents not ready within startup_timeout_s = " +
              std::to_string(s_.launch.startup_timeout_s) +
              " s: " + (missing.empty() ? "endpoints not matched" : missing));
      }
      if (comm::StopRequested()) Abort("stopped by a signal before the run started");
      waiter_.Wait(std::chrono::milliseconds(100));
    }
  }

  // u for step t: every present node's command, waiting up to the deadline; a node whose
  // command did not come gets the fail-safe and is not waited for again until it sends.
  void CollectCommands(long t) {
    const auto started = WallClock::now();
    while (true) {
      Drain(t);
      bool complete = true;
      for (int l = 0; l < num_nodes_; ++l)
        complete = complete && (!present_[l] || pending_[l].count(t));
      if (complete) break;
      const double left_s = s_.launch.command_deadline_s - SecondsSince(started);
      if (left_s <= 0.0 || comm::StopRequested()) break;  // the run ends at this step
      profile_.Switch(kWaitingForCommands);
      waiter_.Wait(std::chrono::microseconds(static_cast<long>(left_s * 1e6) + 1));
    }
    for (int l = 0; l < num_nodes_; ++l) {
      const auto found = pending_[l].find(t);
      if (found != pending_[l].end()) {
        u_(l) = found->second;
        pending_[l].erase(pending_[l].begin(), std::next(found));
        continue;
      }
      if (s_.launch.fail_safe == LaunchOptions::FailSafe::kZero) u_(l) = 0.0;
      misses_.push_back({t, l});
      if (present_[l]) {
        spdlog::warn(
            "grid_sim: no command of {} for step {} within {} s: {}; not waiting for it "
            "until it sends again",
            node_id(l), t, s_.launch.command_deadline_s,
            s_.launch.fail_safe == LaunchOptions::FailSafe::kZero ? "zero input"
                                                                  : "holding the last");
        present_[l] = false;
      }
    }
  }

  // Strict lockstep: u for step t is every node's command. The clock holds while one is
  // missing: an agent that died (its command writer's liveliness lease ran out) is waited
  // for until its restart has caught up, up to restart_timeout_s; then the run fails.
  // False when the run ends at this step (that failure, or a stop).
  bool CollectAllCommands(long t) {
    const auto started = WallClock::now();
    bool holding = false;
    while (true) {
      Drain(t);
      const std::string missing = MissingNodes(t);
      if (missing.empty()) break;
      const double waited_s = SecondsSince(started);
      if (comm::StopRequested()) {
        traj_.failure = "stopped by a signal at step " + std::to_string(t);
        return false;
      }
      if (waited_s > s_.launch.restart_timeout_s) {
        traj_.failure = fmt::format(
            "strict lockstep: no command of {} for step {} within restart_timeout_s = {} s "
            "(command writers not alive: {})",
            missing, t, s_.launch.restart_timeout_s, NotAliveAgents());
        return false;
      }
      if (!holding && waited_s > s_.launch.command_deadline_s) {
        holding = true;
        holds_.push_back({t, 0.0, missing});
        spdlog::warn(
            "grid_sim: step {}: holding the clock for {} (command writers not alive: {}); "
            "waiting up to restart_timeout_s = {} s",
            t, missing, NotAliveAgents(), s_.launch.restart_timeout_s);
      }
      profile_.Switch(kWaitingForCommands);
      waiter_.Wait(std::chrono::milliseconds(100));
      profile_.Switch(kOther);
      WatchLiveliness(t);
    }
    if (holding) {
      holds_.back().wall_s = SecondsSince(started);
      spdlog::info("grid_sim: step {}: every command in after {:.2f} s; the clock goes on", t,
                   holds_.back().wall_s);
    }
    for (int l = 0; l < num_nodes_; ++l) {
      const auto found = pending_[l].find(t);
      u_(l) = found->second;
      pending_[l].erase(pending_[l].begin(), std::next(found));
    }
    return true;
  }

  // The nodes whose command of step t is not in, for the log; empty when all are.
  std::string MissingNodes(long t) const {
    std::string missing;
    for (int l = 0; l < num_nodes_; ++l) {
      if (pending_[l].count(t) == 0) missing += (missing.empty() ? "" : ", ") + node_id(l);
    }
    return missing;
  }

  // The agents whose command writer grid_sim sees no live writer of (the liveliness lease).
  std::string NotAliveAgents() const {
    std::string agents;
    for (const CommandSource& c : commands_) {
      eprosima::fastdds::dds::LivelinessChangedStatus status;
      c.reader->get()->get_liveliness_changed_status(status);
      if (status.alive_count == 0) agents += (agents.empty() ? "" : ", ") + c.agent;
    }
    return agents.empty() ? "none" : agents;
  }

  // Strict lockstep, an agent ready while the run is under way (a restart): the measurements
  // of the steps its actuators' channels hold, again, oldest first, up to the step the clock
  // holds at, each once it has commanded the one kReplayAheadSteps before. Its PMU frames of
  // those steps went with the dead process; an agent of PMUs only is sent the newest step.
  void ReplayTo(const std::string& agent) {
    const auto source = std::find_if(commands_.begin(), commands_.end(),
                                     [&agent](const CommandSource& c) { return c.agent == agent; });
    const long newest = step_;
    const long first =
        source == commands_.end() ? newest : std::max(0L, newest - replay_steps_ + 1);
    spdlog::info("grid_sim: {} is ready at step {}: sending it steps {}..{} again", agent, newest,
                 first, newest);
    AwaitMeasurementReaders();
    if (source != commands_.end()) source->newest_step_heard = -1;  // the dead one's are past
    for (long t = first; t <= newest; ++t) {
      PublishMeasurement(t, traj_.steps[static_cast<std::size_t>(t)]);
      if (source != commands_.end()) AwaitCommandOf(*source, t - kReplayAheadSteps);
    }
    replays_.push_back({{"agent", agent}, {"step", newest}, {"from_step", first}});
  }

  // Until the measurement writer knows every agent's reader (a reader that knows the writer
  // first says ready; what the writer writes before it knows the reader is not sent), or
  // kReplayTimeout.
  void AwaitMeasurementReaders() {
    const auto started = WallClock::now();
    while (measurement_.matched() < static_cast<int>(expected_agents_.size()) &&
           SecondsSince(started) < std::chrono::duration<double>(kReplayTimeout).count()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  // Until `source` sent a command of step t or later, or kReplayTimeout.
  void AwaitCommandOf(const CommandSource& source, long t) {
    const auto started = WallClock::now();
    while (source.newest_step_heard < t && !comm::StopRequested()) {
      if (SecondsSince(started) > std::chrono::duration<double>(kReplayTimeout).count()) {
        spdlog::warn("grid_sim: {} sent no command of step {} after it was sent again",
                     source.agent, t);
        return;
      }
      waiter_.Wait(std::chrono::milliseconds(10));
      DrainCommands(step_);
    }
  }

  // The command writers' liveliness (the topic's QoS): an agent that died, or came back, is
  // logged and reported with the step it was seen at.
  void WatchLiveliness(long t) {
    eprosima::fastdds::dds::LivelinessChangedStatus status;
    for (const CommandSource& c : commands_) {
      eprosima::fastdds::dds::LivelinessChangedStatus of_agent;
      c.reader->get()->get_liveliness_changed_status(of_agent);
      status.alive_count += of_agent.alive_count;
      status.not_alive_count += of_agent.not_alive_count;
      status.alive_count_change += of_agent.alive_count_change;
      status.not_alive_count_change += of_agent.not_alive_count_change;
    }
    if (status.alive_count_change == 0 && status.not_alive_count_change == 0) return;
    // A writer whose participant's lease ran out is removed: alive drops without not_alive.
    if (status.not_alive_count_change > 0 || status.alive_count_change < 0) {
      spdlog::warn(
          "grid_sim: step {}: a command writer lost its liveliness (an agent died?): "
          "{} alive, {} not alive",
          t, status.alive_count, status.not_alive_count);
    }
    liveliness_.push_back(
        {{"step", t}, {"alive", status.alive_count}, {"not_alive", status.not_alive_count}});
  }

  // Realtime: the wall clock paces the loop at step_s. Until step t's tick ends, keep the
  // freshest command of every node; a node whose freshest is older than the deadline gets
  // the fail-safe.
  void CollectFreshest(long t, WallClock::time_point tick_end) {
    while (true) {
      ForEachCommand([this](int l, long step, double value) {
        if (step < freshest_step_[l]) return;
        freshest_[l] = value;
        freshest_step_[l] = step;
      });
      const auto now = WallClock::now();
      if (now >= tick_end) {
        lateness_ms_.push_back(1e3 * std::chrono::duration<double>(now - tick_end).count());
        break;
      }
      profile_.Switch(kWaitingForCommands);
      waiter_.Wait(std::chrono::duration_cast<std::chrono::microseconds>(tick_end - now));
    }
    const long deadline_steps = std::lround(s_.launch.command_deadline_s / s_.step_s);
    for (int l = 0; l < num_nodes_; ++l) {
      if (freshest_step_[l] >= 0 && t - freshest_step_[l] <= deadline_steps) {
        u_(l) = freshest_[l];
        command_age_steps_.push_back(static_cast<double>(t - freshest_step_[l]));
        continue;
      }
      if (s_.launch.fail_safe == LaunchOptions::FailSafe::kZero) u_(l) = 0.0;
      if (freshest_step_[l] >= 0) misses_.push_back({t, l});
    }
  }

  // Every command that arrived, as (control node, step, value): those its topic's checks
  // admit (process/payload_checks.hpp); any other is counted, logged once per topic and
  // reason, and dropped.
  template <class Use>
  void ForEachCommand(const Use& use) {
    profile_.Switch(kTakingCommands);
    for (CommandSource& source : commands_) {
      for (const msg::CommandFrame& f : source.reader->Take()) {
        const std::size_t n = f.control_node().size();
        if (f.step().size() != n || f.value().size() != n) {
          Refused(source, process::Refusal::kMalformed,
                  fmt::format("a frame of {} nodes, {} steps and {} values", n, f.step().size(),
                              f.value().size()));
          continue;
        }
        if (n > 0) {
          profile_.Arrived(source.agent, static_cast<long>(f.step().back()));
          source.newest_step_heard =
              std::max(source.newest_step_heard, static_cast<long>(f.step().back()));
        }
        for (std::size_t k = 0; k < n; ++k) {
          const int l = f.control_node()[k];
          const auto step = static_cast<long>(f.step()[k]);
          const double value = f.value()[k];
          if (const auto refusal = source.checks->Check(l, step, value, step_)) {
            Refused(source, *refusal,
                    fmt::format("node {} step {} value {} at step {}", l, step, value, step_));
            continue;
          }
          use(l, step, value);
        }
      }
    }
  }

  void Refused(const CommandSource& source, process::Refusal why, const std::string& what) {
    if (!refused_.Add(source.topic, why)) return;
    spdlog::warn(
        "grid_sim: {}: refused a command ({}: {}); the next ones of this kind only "
        "counted (grid_sim.json, \"refused\")",
        source.topic, process::RefusalName(why), what);
  }

  void Drain(long t) {
    DrainCommands(t);
    for (const msg::AgentStatus& st : status_.Take()) {
      if (st.state() == msg::kAgentFailed)
        spdlog::error("grid_sim: {} failed: {}", st.agent(), st.message());
      const bool run_agent = st.role() == msg::kRoleRunAgent && expected_agents_.count(st.agent());
      if (st.state() == msg::kAgentReady && run_agent && s_.launch.strict()) ReplayTo(st.agent());
    }
  }

  // The commands that came, kept by node and step; a node not waited for is again.
  void DrainCommands(long t) {
    ForEachCommand([this, t](int l, long step, double value) {
      if (!present_[l]) {  // any command, even a late one: wait for this node again
        spdlog::info("grid_sim: {} is back (command for step {} at step {})", node_id(l), step, t);
        present_[l] = true;
      }
      if (step < t) return;  // late: that step is past
      pending_[l][step] = value;
    });
  }

  // Every agent done or failed, and the report of each one done in the run folder.
  void WaitForAgentsDone() {
    const auto started = WallClock::now();
    std::set<std::string> ended, done, reported;
    const auto all_in = [&] {
      return ended.size() == expected_agents_.size() &&
             std::includes(reported.begin(), reported.end(), done.begin(), done.end());
    };
    while (SecondsSince(started) < 5.0 && !all_in() && !comm::StopRequested()) {
      for (const msg::AgentStatus& st : status_.Take()) {
        if (st.role() != msg::kRoleRunAgent || expected_agents_.count(st.agent()) == 0) continue;
        if (st.state() != msg::kAgentReady) ended.insert(st.agent());
        if (st.state() == msg::kAgentDone) done.insert(st.agent());
      }
      KeepReports(&reported);
      waiter_.Wait(std::chrono::milliseconds(50));
    }
    KeepReports(&reported);
    std::string missing;
    for (const std::string& a : expected_agents_) {
      if (ended.count(a) == 0) missing += " " + a;
    }
    spdlog::info("grid_sim: {} of {} agents done after {:.2f} s{}", ended.size(),
                 expected_agents_.size(), SecondsSince(started),
                 missing.empty() ? "" : "; not heard of:" + missing);
    if (!kept_over_dds_.empty()) {
      spdlog::info(
          "grid_sim: kept the reports of {} sent over DDS (their run folders are not this one)",
          fmt::join(kept_over_dds_, ", "));
    }
  }

  // The reports that came, into this run folder where the agent's own is not there (an
  // agent of another host) or is another run's. What came over the network is checked
  // before it is written, and written as it came: the agent's own text.
  void KeepReports(std::set<std::string>* reported) {
    for (const ReportSource& source : reports_) {
      for (const msg::AgentReport& r : source.reader->Take()) {
        if (!IsReportOf(r, source.agent)) {
          spdlog::warn(
              "grid_sim: a report on {}'s topic is not {}'s JSON report of at most {} bytes: "
              "dropped",
              source.agent, source.agent, kMaxReportBytes);
          continue;
        }
        reported->insert(source.agent);
        const std::string path = process::AgentReportPath(run_dir_, source.agent);
        std::ifstream in(path);
        if (in && std::string(std::istreambuf_iterator<char>(in), {}) == r.json())
          continue;  // the agent's
        WriteFileAtomically(path, r.json());
        kept_over_dds_.push_back(source.agent);
      }
    }
  }

  static bool IsReportOf(const msg::AgentReport& r, const std::string& agent) {
    if (r.agent() != agent || r.json().size() > kMaxReportBytes) return false;
    const nlohmann::json report = nlohmann::json::parse(r.json(), nullptr, false);
    return report.is_object() && report.contains("agent") && report["agent"] == agent;
  }

  // An agent's report is tens of kB (its latency log is bounded); a bound on what a
  // participant on the domain can make grid_sim write.
  static constexpr std::size_t kMaxReportBytes = std::size_t{16} << 20;

  // Before the run: the agents, not the plant, let it down.
  [[noreturn]] void Abort(const std::string& reason) {
    Announce(msg::kRunAborted, -1, reason);
    throw comm::CommunicationError("grid_sim: " + reason);
  }

  void Progress(long done, long total) const {
    std::ofstream(run_dir_ + "/progress") << done << " " << total << "\n";
    spdlog::info("grid_sim: step {}/{}", done, total);
  }

  void WriteResults() {
    WriteTrajectoryCsv(run_dir_ + "/trajectory.csv", s_, traj_);
    nlohmann::json misses = nlohmann::json::array();
    for (const DeadlineMiss& m : misses_)
      misses.push_back({{"step", m.step}, {"node", node_id(m.node)}});
    const long steps = static_cast<long>(traj_.inputs.size());
    const nlohmann::json report = {
        {"scenario", s_.file},
        {"mode", s_.launch.mode == LaunchOptions::TimeMode::kLockstep ? "lockstep" : "realtime"},
        {"steps", steps},
        {"failure", traj_.failure},
        {"wall_s", wall_s_},
        {"wall_per_step_ms", steps > 0 ? 1e3 * wall_s_ / steps : 0.0},
        {"pace", {{"every_steps", kProgressSteps}, {"wall_s", wall_s_at_progress_}}},
        {"fail_safe", s_.launch.fail_safe == LaunchOptions::FailSafe::kZero ? "zero" : "hold_last"},
        {"measures", process::MetricsJson(Measure(traj_, s_.grid),
                                          InterAreaModesSeen(traj_, LastDisturbanceEnd(s_)))},
        {"lockstep",
         s_.launch.lockstep == LaunchOptions::Lockstep::kStrict ? "strict" : "deadline"},
        {"equivalent", Equivalent()},
        {"deadline_misses", misses},
        {"clock_holds", HoldsJson()},
        {"replays", replays_},
        {"command_liveliness_changes", liveliness_},
        {"payload_checks", checks_on_},
        {"refused", refused_.Json()},
        {"realtime",
         {{"tick_lateness_ms_p50", Percentile(lateness_ms_, 0.5)},
          {"tick_lateness_ms_p99", Percentile(lateness_ms_, 0.99)},
          {"command_age_steps_p50", Percentile(command_age_steps_, 0.5)},
          {"command_age_steps_p99", Percentile(command_age_steps_, 0.99)}}},
        {"step_profile", profile_.Json()},
        {"timeline_unix_s", timeline_},
        {"messages_written", participant_.traffic().written},
        {"messages_taken", participant_.traffic().taken},
        {"peak_rss_kib", comm::Participant::PeakRssKib()}};
    WriteFileAtomically(run_dir_ + "/grid_sim.json", report.dump(2) + "\n");
  }

  // Whether grid_sim's side of the run is the in-process one: lockstep to the horizon, every
  // step with every command (no fail-safe input). The summary adds the actuators' side.
  bool Equivalent() const {
    return s_.launch.mode == LaunchOptions::TimeMode::kLockstep && traj_.failure.empty() &&
           misses_.empty() && static_cast<long>(traj_.inputs.size()) == NumSteps(s_);
  }

  nlohmann::json HoldsJson() const {
    nlohmann::json holds = nlohmann::json::array();
    for (const ClockHold& h : holds_)
      holds.push_back({{"step", h.step}, {"wall_s", h.wall_s}, {"waited_for", h.waited_for}});
    return holds;
  }

  static constexpr std::chrono::milliseconds kReplayTimeout{2000};

  std::string node_id(int l) const {
    const int ng = static_cast<int>(s_.grid.generators.size());
    return l < ng ? s_.grid.generators[l].id + ".dV" : s_.grid.vscs[l - ng].id + ".dP";
  }

  const Scenario& s_;
  std::string run_dir_;
  Eigen::MatrixXd k_;
  int num_nodes_;
  comm::Participant participant_;
  MeasurementWriter measurement_;
  ClockWriter clock_;
  PolicyWriter policy_;
  bool checks_on_ = process::PayloadChecksOn();
  process::RefusalCounts refused_;
  long step_ = -1;  // the step whose measurement is out: the newest a command can be for
  std::vector<CommandSource> commands_;
  std::vector<ReportSource> reports_;
  std::vector<std::string> kept_over_dds_;
  StatusReader status_;
  comm::DataWaiter waiter_;
  std::set<std::string> expected_agents_;
  std::vector<std::map<long, double>> pending_;  // commands by step, per node
  std::vector<bool> present_;
  Eigen::VectorXd u_;
  Trajectory traj_;
  std::vector<DeadlineMiss> misses_;
  std::vector<ClockHold> holds_;
  nlohmann::json replays_ = nlohmann::json::array();
  long replay_steps_ = process::RestartReplaySteps(s_);
  nlohmann::json liveliness_ = nlohmann::json::array();
  std::vector<double> freshest_ = std::vector<double>(num_nodes_, 0.0);  // realtime
  std::vector<long> freshest_step_ = std::vector<long>(num_nodes_, -1);
  std::vector<double> lateness_ms_;  // per tick: how late the loop woke
  std::vector<double> command_age_steps_;
  double wall_s_ = 0.0;
  std::vector<double> wall_s_at_progress_;  // after steps 100, 200, ...: the run's pace
  process::StepProfile profile_;
  // When grid_sim was up (its participant and endpoints made), its agents ready, its steps
  // began and ended: the launch lines these up against its own start and end.
  nlohmann::json timeline_ = {{"up", process::UnixSeconds()}};
};

GridServer::GridServer(const Scenario& s, const std::string& run_dir)
    : impl_(std::make_unique<Impl>(s, run_dir)) {}
GridServer::~GridServer() = default;
void GridServer::AwaitAgents() { impl_->AwaitAgents(); }
void GridServer::Run() { impl_->Run(); }
void GridServer::Finish() { impl_->Finish(); }

}  // namespace wadc::grid_sim
