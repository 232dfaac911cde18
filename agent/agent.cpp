#include "agent/agent.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "agent/actuator.hpp"
#include "agent/agent_report.hpp"
#include "agent/link_health.hpp"
#include "agent/pmu_publishers.hpp"
#include "comm/comm_error.hpp"
#include "comm/endpoints.hpp"
#include "comm/link_emulation.hpp"
#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"

namespace wadc::agent {
namespace {

using Clock = std::chrono::steady_clock;
namespace topic = comm::topic;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

// The agent's loop: PMUs forward measurements, actuators command each step the clock has
// opened once their samples are complete; the status topic tells grid_sim when it is ready.
class Agent::Impl {
 public:
  Impl(const Scenario& s, const process::AgentSpec& spec)
      : s_(s),
        spec_(spec),
        emulated_links_(spec.control_nodes.empty() ? nullptr : comm::TransportLinks(s)),
        participant_(spec.name, s.launch.domain_id, comm::RunProfileFiles(s), emulated_links_),
        clock_(participant_, topic::kClock, topic::kClock),
        policy_(participant_, topic::kPolicy, topic::kPolicy),
        status_(participant_, topic::kStatus, topic::kStatus),
        links_(spec.name, static_cast<int>(s.grid.generators.size()), s.launch.command_deadline_s),
        latency_(static_cast<int>(s.grid.generators.size())) {
    waiter_.Attach(clock_);
    waiter_.Attach(policy_);
    if (!spec.pmu_generators.empty()) {
      measurement_ = std::make_unique<comm::MeasurementReader>(participant_, topic::kMeasurement, topic::kMeasurement);
      pmu_publishers_ = std::make_unique<PmuPublishers>(participant_, s, spec.pmu_generators);
      waiter_.Attach(*measurement_);
    }
    if (!spec.control_nodes.empty()) {
      pmu_reader_ = std::make_unique<comm::PmuReader>(participant_, topic::kPmu, comm::kWamsProfile);
      command_ = std::make_unique<comm::CommandWriter>(participant_, topic::kCommand, topic::kCommand);
      waiter_.Attach(*pmu_reader_);
      MakeActuators();
    }
  }

  void Serve() {
    const double silence_s = std::max(10.0, 10.0 * s_.launch.command_deadline_s);
    auto last_heard = Clock::now();
    const auto started = Clock::now();
    while (!finished_) {
      const bool woke = waiter_.Wait(std::chrono::milliseconds(200));
      if (woke) last_heard = Clock::now();
      const long taken = participant_.traffic().taken;
      TakeAndCommand();
      wakeups_ += woke;
      empty_wakeups_ += woke && participant_.traffic().taken == taken;
      if (!announced_ && SecondsSince(started) > next_report_s_) {
        next_report_s_ += 5.0;
        spdlog::info("{}: waiting to be ready: {}", spec_.name, Readiness());
      }
      if (!running_ && SecondsSince(started) > s_.launch.startup_timeout_s) {
        Fail("grid_sim did not start the run within startup_timeout_s = " +
             std::to_string(s_.launch.startup_timeout_s) + " s");
      }
      if (running_ && !woke) LogBlockers();
      if (comm::StopRequested()) {
        reason_ = "stopped by a signal";
        break;
      }
      if (running_ && SecondsSince(last_heard) > silence_s) {
        Fail("nothing heard from grid_sim for " + std::to_string(silence_s) + " s");
      }
    }
  }

  void Finish(const std::string& run_dir) {
    WriteReport(run_dir);
    Announce(msg::kAgentDone, reason_);
  }

 private:
  void MakeActuators() {
    const std::vector<ControlNode> nodes = ControlNodes(s_.grid, true);
    const int ng = static_cast<int>(s_.grid.generators.size());
    // Links emulated in the transport deliver each sample when its delay has passed.
    const ChannelModel channel = emulated_links_ ? IdealChannel(ng) : s_.channel;
    const Actuator::Delays delays = emulated_links_ ? Actuator::Delays::kInTransport : Actuator::Delays::kInModel;
    for (int l : spec_.control_nodes) actuators_.emplace_back(nodes[l], l, channel, ng, delays);
  }

  // One wake-up's work: what arrived, readiness, the commands it allows.
  void TakeAndCommand() {
    for (const msg::SimClock& c : clock_.Take()) OnClock(c);
    for (const msg::Policy& p : policy_.Take()) {
      for (Actuator& a : actuators_) {
        if (a.index() == p.control_node()) a.SetGainRow(p.gain_row(), p.version());
      }
    }
    if (measurement_) {
      for (const msg::PlantMeasurement& m : measurement_->Take()) OnMeasurement(m);
    }
    if (pmu_reader_) {
      for (const msg::PmuSample& p : pmu_reader_->Take()) OnPmuSample(p);
      links_.Check(Clock::now());
    }
    if (!announced_ && Ready()) {
      Announce(msg::kAgentReady, "");
      announced_ = true;
    }
    if (announced_ && running_) CommandSteps();
  }

  void OnClock(const msg::SimClock& c) {
    if (c.phase() == msg::kRunRunning) {
      // Joining a run under way (a restarted agent): the steps before the first measurement
      // (or PMU sample) it receives are past for it.
      if (!running_ && c.step() > 0) joining_ = true;
      running_ = true;
      if (c.step() > clock_step_) clock_seen_ = Clock::now();
      clock_step_ = std::max<long>(clock_step_, c.step());
    } else if (c.phase() == msg::kRunFinished || c.phase() == msg::kRunAborted) {
      finished_ = true;
      reason_ = c.reason();
    }
  }

  void OnMeasurement(const msg::PlantMeasurement& m) {
    JoinAt(m.step());
    pmu_publishers_->Publish(m);
    if (!emulated_links_) return;
    const Eigen::Map<const Eigen::VectorXd> x(m.wadc_state().data(), static_cast<Eigen::Index>(m.wadc_state().size()));
    for (Actuator& a : actuators_) a.ReceiveOwn(static_cast<long>(m.step()), x);
  }

  void OnPmuSample(const msg::PmuSample& p) {
    if (!measurement_) JoinAt(p.step());
    const Eigen::Map<const Eigen::Vector4d> x(p.state().data());
    for (Actuator& a : actuators_) {
      a.Receive(p.generator(), static_cast<long>(p.step()), x, p.quality() == msg::kSampleValid);
    }
    links_.MarkAlive(p.generator(), p.step());
    latency_.Add(p.generator(), 1e3 * (WallSeconds() - p.wall_time_s()));
  }

  // Each actuator's commands of the steps the clock opened (lockstep), or of the clock's
  // newest step (realtime), onto the command topic.
  void CommandSteps() {
    const bool realtime = s_.launch.mode == LaunchOptions::TimeMode::kRealtime;
    const bool force = SecondsSince(clock_seen_) > 0.5 * s_.step_s;
    for (Actuator& a : actuators_) {
      const std::vector<agent::Command> commands =
          realtime ? a.CommandFreshest(clock_step_, force, s_.step_s, links_.down())
                   : a.CommandUpTo(clock_step_, s_.step_s, links_.down());
      for (const agent::Command& c : commands) Write(a.index(), c);
    }
  }

  void Write(int control_node, const agent::Command& c) {
    msg::ActuatorCommand m;
    m.control_node(static_cast<int16_t>(control_node));
    m.step(c.step);
    m.value(c.value);
    m.oldest_sample_age_s(c.oldest_sample_age_s);
    command_->Write(m);
  }

  void JoinAt(long step) {
    if (!joining_) return;
    joining_ = false;
    for (Actuator& a : actuators_) a.StartAt(step);
    spdlog::warn("{}: joined the run at step {}", spec_.name, step);
  }

  void LogBlockers() const {
    for (const Actuator& a : actuators_) {
      const std::string b = a.Blocker(clock_step_);
      if (!b.empty()) spdlog::warn("{}: {}", spec_.name, b);
    }
  }

  // Policy rows for every actuator, and every endpoint grid_sim's step needs is matched.
  bool Ready() const {
    const int actuator_processes = s_.launch.area_agents + s_.launch.vsc_agents;
    const bool policies = std::all_of(actuators_.begin(), actuators_.end(),
                                      [](const Actuator& a) { return a.has_policy(); });
    const bool pmus = !pmu_publishers_ ||
                      (measurement_->matched() >= 1 && pmu_publishers_->Matched(actuator_processes));
    // Both sides of every WAMS link: a writer that knows this reader before the reader knows
    // it sends samples the reader drops until discovery completes (seconds, not steps).
    const int pmu_links = static_cast<int>(s_.grid.generators.size());
    const bool links = !pmu_reader_ || pmu_reader_->matched() >= pmu_links;
    const bool commands = !command_ || command_->matched() >= 1;
    return policies && pmus && links && commands;
  }

  // What Ready() waits for, for the log.
  std::string Readiness() const {
    int policies = 0;
    for (const Actuator& a : actuators_) policies += a.has_policy();
    std::string out = "policies " + std::to_string(policies) + "/" + std::to_string(actuators_.size());
    if (pmu_publishers_) out += ", measurement readers matched " + std::to_string(measurement_->matched());
    if (pmu_reader_) out += ", PMU links matched " + std::to_string(pmu_reader_->matched());
    if (command_) out += ", command writer matched " + std::to_string(command_->matched());
    return out;
  }

  void Announce(msg::AgentState state, const std::string& message) {
    msg::AgentStatus st;
    st.agent(spec_.name);
    st.role(msg::kRoleRunAgent);
    st.state(state);
    st.policy_version(actuators_.empty() ? 0u : actuators_.front().version());
    st.message(message);
    status_.Write(st);
  }

  [[noreturn]] void Fail(const std::string& message) {
    Announce(msg::kAgentFailed, message);
    status_.AwaitDelivery(comm::kLastStatusTimeout);
    throw comm::CommunicationError(spec_.name + ": " + message);
  }

  // PMU instances (SG links) that went silent past their profile's deadline, in all.
  long PmuDeadlineMisses() const {
    if (!pmu_reader_) return 0;
    eprosima::fastdds::dds::RequestedDeadlineMissedStatus status;
    pmu_reader_->get()->get_requested_deadline_missed_status(status);
    return status.total_count;
  }

  void WriteReport(const std::string& run_dir) {
    nlohmann::json actuators = nlohmann::json::array();
    for (const Actuator& a : actuators_) {
      actuators.push_back(ActuatorReport(a, s_.grid, s_.step_s, emulated_links_.get()));
    }
    nlohmann::json pmus = nlohmann::json::array();
    for (int g : spec_.pmu_generators) pmus.push_back(s_.grid.generators[g].id);
    const nlohmann::json report = {{"agent", spec_.name}, {"run_end", reason_},
                                   {"pmus", pmus}, {"actuators", actuators},
                                   {"pmu_to_actuator_latency_ms", latency_.Overall()},
                                   {"links_received", latency_.PerLink(s_.grid, emulated_links_.get())},
                                   {"pmu_deadline_misses", PmuDeadlineMisses()},
                                   {"links_emulated_in_transport", emulated_links_ != nullptr},
                                   {"loop_wakeups", wakeups_},
                                   {"loop_wakeups_without_data", empty_wakeups_},
                                   {"messages_written", participant_.traffic().written},
                                   {"messages_taken", participant_.traffic().taken},
                                   {"peak_rss_kib", comm::Participant::PeakRssKib()}};
    std::ofstream(run_dir + "/" + spec_.name + ".json") << report.dump(2) << "\n";
  }

  const Scenario& s_;
  process::AgentSpec spec_;
  std::shared_ptr<comm::LinkEmulation> emulated_links_;  // the WAMS links in the transport, or null
  comm::Participant participant_;
  comm::ClockReader clock_;
  comm::PolicyReader policy_;
  comm::StatusWriter status_;
  std::unique_ptr<comm::MeasurementReader> measurement_;
  std::unique_ptr<PmuPublishers> pmu_publishers_;
  std::unique_ptr<comm::PmuReader> pmu_reader_;
  std::unique_ptr<comm::CommandWriter> command_;
  std::vector<Actuator> actuators_;
  comm::DataWaiter waiter_;
  LinkHealth links_;
  LatencyLog latency_;
  bool joining_ = false;
  Clock::time_point clock_seen_;  // when the clock's newest step arrived
  bool announced_ = false;
  long wakeups_ = 0;        // the loop's: what a step costs in context switches
  long empty_wakeups_ = 0;  // of those, with nothing to take
  double next_report_s_ = 5.0;
  bool running_ = false;
  bool finished_ = false;
  long clock_step_ = -1;
  std::string reason_;
};

Agent::Agent(const Scenario& s, const process::AgentSpec& spec)
    : impl_(std::make_unique<Impl>(s, spec)) {}
Agent::~Agent() = default;
void Agent::Serve() { impl_->Serve(); }
void Agent::Finish(const std::string& run_dir) { impl_->Finish(run_dir); }

}  // namespace wadc::agent
