#include "agent/agent.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "agent/actuator.hpp"
#include "agent/agent_report.hpp"
#include "agent/link_health.hpp"
#include "agent/pmu_publishers.hpp"
#include "comm/comm_error.hpp"
#include "comm/endpoints.hpp"
#include "comm/link_emulation.hpp"
#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"
#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/stopwatch.hpp"
#include "process/payload_checks.hpp"
#include "process/run_report.hpp"
#include "process/step_profile.hpp"

namespace wadc::agent {
namespace {

using Clock = SteadyClock;
namespace topic = comm::topic;

// The loop's phases, for the step profile (process/step_profile.hpp).
enum Phase { kWaiting, kTaking, kPublishingPmu, kComputing, kWritingCommands };

}  // namespace

// The agent's loop: PMUs forward measurements, actuators command each step the measurement
// has opened once their samples are complete; the status topic tells grid_sim when it is
// ready.
class Agent::Impl {
 public:
  Impl(const Scenario& s, const process::AgentSpec& spec)
      : s_(s),
        spec_(spec),
        emulated_links_(spec.control_nodes.empty() ? nullptr : comm::TransportLinks(s)),
        participant_(spec.name, s.launch.domain_id, comm::RunProfileFiles(s), emulated_links_,
                     {s.launch.security_dir}),
        clock_(participant_, topic::kClock, topic::kClock),
        policy_(participant_, topic::kPolicy, topic::kPolicy),
        status_(participant_, topic::kStatus, topic::kStatus),
        measurement_(participant_, topic::kMeasurement, topic::kMeasurement),
        links_(spec.name, static_cast<int>(s.grid.generators.size()), LinkPatience(s)),
        latency_(static_cast<int>(s.grid.generators.size())),
        profile_({"waiting", "taking", "publishing PMU frames", "computing", "writing commands"}) {
    waiter_.Attach(clock_);
    waiter_.Attach(policy_);
    waiter_.Attach(measurement_);
    const auto frames =
        emulated_links_ ? PmuPublishers::Frames::kPerGenerator : PmuPublishers::Frames::kPerArea;
    if (!spec.pmu_generators.empty()) {
      pmu_publishers_ =
          std::make_unique<PmuPublishers>(participant_, s, spec.pmu_generators, frames);
    }
    if (!spec.control_nodes.empty()) {
      if (!checks_on_) spdlog::warn("{}: payload checks off (a test-only switch)", spec.name);
      OpenWamsReaders(frames);
      command_ = std::make_unique<comm::CommandWriter>(participant_, topic::CommandOf(spec.name),
                                                       topic::kCommand);
      MakeActuators();
    }
  }

  void Serve() {
    // Strict lockstep: grid_sim holds the clock, silent, while a dead agent restarts.
    const double silence_s =
        std::max({10.0, 10.0 * s_.launch.command_deadline_s,
                  s_.launch.strict() ? s_.launch.restart_timeout_s + 10.0 : 0.0});
    auto last_heard = Clock::now();
    const auto started = Clock::now();
    while (!finished_) {
      profile_.Switch(kWaiting);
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

  // The report into this host's run folder and to grid_sim, whose run folder may be another
  // host's; then Done.
  void Finish(const std::string& run_dir) {
    const std::string report = Report().dump(2) + "\n";
    WriteFileAtomically(process::AgentReportPath(run_dir, spec_.name), report);
    std::unique_ptr<comm::ReportWriter> writer;
    if (GridSimExpects()) {  // a lone pmu_publisher's report has no reader
      // The writer only now: made with the others, its match with grid_sim's reader added
      // to every secure start-up's handshakes, and made it slower by a second in some runs.
      writer = std::make_unique<comm::ReportWriter>(participant_, topic::ReportOf(spec_.name),
                                                    topic::kReport);
      msg::AgentReport sample;
      sample.agent(spec_.name);
      sample.json(report);
      writer->Write(sample);
    }
    Announce(msg::kAgentDone, reason_);
    // A process that exits right after a write can take the sample with it (its shared
    // memory goes before the reader took it): grid_sim then waits out its 5 s for this one.
    status_.AwaitDelivery(comm::kLastStatusTimeout);
    if (writer) writer->AwaitDelivery(comm::kLastStatusTimeout);
  }

 private:
  // The PMU frames of one area, as its actuators receive them.
  struct WamsReader {
    int area_id = 0;
    std::string topic;
    std::unique_ptr<comm::PmuReader> reader;
    std::optional<process::PmuChecks> checks;  // what it admits: area <id>'s SGs
    int streams = 0;                           // the PMU streams (writers) of the area it expects
    std::string source;                        // its name in the step profile
  };

  // A reader per area whose frames its actuators may use (the case's WAMS graph), each
  // expecting that area's PMU streams.
  void OpenWamsReaders(PmuPublishers::Frames frames) {
    for (int area_id : process::WamsAreas(s_, spec_)) {
      WamsReader& r = wams_.emplace_back();
      r.area_id = area_id;
      r.topic = topic::PmuOfArea(area_id);
      r.reader = std::make_unique<comm::PmuReader>(participant_, r.topic, comm::kWamsProfile);
      r.checks.emplace(s_, area_id, checks_on_);
      r.source = "area-" + std::to_string(area_id) + " PMU";
      for (int g = 0; g < static_cast<int>(s_.grid.generators.size()); ++g) {
        r.streams += s_.grid.AreaOfGenerator(g) == area_id;
      }
      if (frames == PmuPublishers::Frames::kPerArea) r.streams = std::min(r.streams, 1);
      waiter_.Attach(*r.reader);
    }
    std::vector<int> reached;
    for (int g = 0; g < static_cast<int>(s_.grid.generators.size()); ++g) {
      const int area_id = s_.grid.AreaOfGenerator(g);
      if (Receives(area_id)) reached.push_back(g);
    }
    links_.Watch(reached);
  }

  void MakeActuators() {
    const std::vector<ControlNode> nodes = ControlNodes(s_.grid, true);
    const int ng = static_cast<int>(s_.grid.generators.size());
    // Links emulated in the transport deliver each sample when its delay has passed; the
    // wait time then holds on arrival, by this process's clock (OnPmuFrame), not in steps.
    ChannelModel channel =
        ReceivingChannel(s_, emulated_links_ ? IdealChannel(ng) : ScenarioLinks(s_));
    if (emulated_links_) channel.checks.wait_steps = SampleChecks::kNoWait;
    const Actuator::Delays delays =
        emulated_links_ ? Actuator::Delays::kInTransport : Actuator::Delays::kInModel;
    for (int l : spec_.control_nodes) actuators_.emplace_back(nodes[l], l, channel, ng, delays);
  }

  // One wake-up's work: what arrived, readiness, the commands it allows.
  void TakeAndCommand() {
    profile_.Switch(kTaking);
    for (const msg::SimClock& c : clock_.Take()) OnClock(c);
    for (const msg::Policy& p : policy_.Take()) OnPolicy(p);
    for (const msg::PlantMeasurement& m : measurement_.Take()) OnMeasurement(m);
    for (WamsReader& r : wams_) {
      for (const msg::PmuFrame& f : r.reader->Take()) OnPmuFrame(r, f);
    }
    if (!wams_.empty()) links_.Check(Clock::now());
    if (!announced_ && Ready()) {
      // Ready once the run is under way: a restart, whose missed steps grid_sim sends again.
      rejoining_ = rejoining_ || (running_ && s_.launch.strict());
      Announce(msg::kAgentReady, "");
      announced_ = true;
    }
    if (announced_ && running_) CommandSteps();
  }

  // The clock carries the run's phases; its steps come with the measurement.
  void OnClock(const msg::SimClock& c) {
    if (c.phase() == msg::kRunRunning) running_ = true;
    if (c.phase() == msg::kRunFinished || c.phase() == msg::kRunAborted) {
      finished_ = true;
      reason_ = c.reason();
    }
  }

  void OnPolicy(const msg::Policy& p) {
    for (Actuator& a : actuators_) {
      if (a.index() != p.control_node()) continue;
      a.SetGainRow(p.gain_row(), p.version());
      RequireWamsReaches(a);
    }
  }

  // The measurement of step t opens step t: the lockstep barrier and, in realtime, the tick.
  void OnMeasurement(const msg::PlantMeasurement& m) {
    const long t = static_cast<long>(m.step());
    running_ = true;
    JoinIfFirst(t);
    if (t > clock_step_) {
      clock_step_ = t;
      clock_seen_ = Clock::now();
      profile_.BeginStep(t);
    }
    // A step again (grid_sim's replay for a restarted agent): its frames are out already.
    if (pmu_publishers_ && t > pmu_published_step_) {
      profile_.Switch(kPublishingPmu);
      pmu_publishers_->Publish(m);
      pmu_published_step_ = t;
      profile_.Switch(kTaking);
    }
    if (rejoining_) {
      ReceiveMissedFrames(m);
      // Step by step: a burst of the steps sent again must not run past the channels' rings.
      if (announced_) CommandSteps();
    }
    if (!emulated_links_) return;
    const Eigen::Map<const Eigen::VectorXd> x(m.wadc_state().data(),
                                              static_cast<Eigen::Index>(m.wadc_state().size()));
    for (Actuator& a : actuators_) a.ReceiveOwn(t, x);
  }

  // Strict lockstep, a restarted agent: the PMU frames of the steps grid_sim sends again went
  // with the dead process. Over those steps (RestartReplaySteps after the first it heard),
  // every SG's samples are also the measurement's states, the numbers its PMU sent
  // (PmuPublishers; delays and losses are the receiving channel's), so that its actuators'
  // channels hold what they held before the kill, and no step waits for a frame while the
  // ring of the links' delays moves on.
  void ReceiveMissedFrames(const msg::PlantMeasurement& m) {
    const auto t = static_cast<long>(m.step());
    if (t >= first_step_heard_ + replay_steps_) {
      rejoining_ = false;
      return;
    }
    const int ng = static_cast<int>(s_.grid.generators.size());
    for (int g = 0; g < ng && kStates * (g + 1) <= static_cast<int>(m.wadc_state().size()); ++g) {
      const Eigen::Map<const Eigen::Vector4d> x(m.wadc_state().data() + kStates * g);
      for (Actuator& a : actuators_) a.Receive(g, t, x, x.allFinite());
    }
  }

  void OnPmuFrame(WamsReader& r, const msg::PmuFrame& f) {
    const auto step = static_cast<long>(f.step());
    if (const auto refusal = r.checks->CheckFrame(f.area(), step, clock_step_)) {
      Refused(r, *refusal, fmt::format("area {} step {} at step {}", f.area(), step, clock_step_));
      return;
    }
    JoinIfFirst(step);
    profile_.Arrived(r.source, step);
    const double latency_ms = 1e3 * (process::UnixSeconds() - f.wall_time_s());
    // In realtime the wait time holds on this host's clock (a PDC's: the PMUs' stamps are GPS
    // time) for the delay on the wire; the channel counts the model's in steps.
    const bool stale = s_.launch.mode == LaunchOptions::TimeMode::kRealtime &&
                       s_.sample_checks.LateOnArrival(1e-3 * latency_ms, s_.step_s);
    for (std::size_t k = 0; k < f.generators().size(); ++k) {
      const int g = f.generators()[k];
      if (4 * (k + 1) > f.state().size()) {
        Refused(r, process::Refusal::kMalformed, fmt::format("{} states", f.state().size()));
        break;
      }
      const bool valid = k < f.valid().size() && f.valid()[k];
      const double* states = f.state().data() + 4 * k;
      if (const auto refusal = r.checks->CheckSample(g, step, states, valid, clock_step_)) {
        Refused(r, *refusal, fmt::format("SG {} step {} at step {}", g, step, clock_step_));
        continue;
      }
      const Eigen::Map<const Eigen::Vector4d> x(states);
      for (Actuator& a : actuators_) {
        if (stale) {
          a.ReceiveLate(g, step, x, valid);
        } else {
          a.Receive(g, step, x, valid);
        }
      }
      links_.MarkAlive(g, f.step());
      latency_.Add(g, latency_ms);
    }
  }

  void Refused(const WamsReader& r, process::Refusal why, const std::string& what) {
    if (!refused_.Add(r.topic, why)) return;
    spdlog::warn(
        "{}: {}: refused a PMU frame ({}: {}); the next ones of this kind only counted "
        "({}.json, \"refused\")",
        spec_.name, r.topic, process::RefusalName(why), what, spec_.name);
  }

  // Whether this agent is one of the run's, whose reports grid_sim gathers.
  bool GridSimExpects() const {
    const std::vector<process::AgentSpec> all = process::AllAgents(s_);
    return std::any_of(all.begin(), all.end(),
                       [this](const process::AgentSpec& a) { return a.name == spec_.name; });
  }

  // Whether area `area_id`'s PMU frames come to this agent.
  bool Receives(int area_id) const {
    return std::any_of(wams_.begin(), wams_.end(),
                       [area_id](const WamsReader& r) { return r.area_id == area_id; });
  }

  // A gain row over DDS keeps to the WAMS graph: the agent receives no other area's frames.
  void RequireWamsReaches(const Actuator& a) {
    for (int g : a.used_links()) {
      const int area_id = s_.grid.AreaOfGenerator(g);
      if (Receives(area_id)) continue;
      Refuse("the policy row of " + a.channel().node().id + " uses " + s_.grid.generators[g].id +
             " of area " + std::to_string(area_id) + ", whose PMU frames do not reach " +
             spec_.name +
             " (the case's WAMS graph): a gain over DDS keeps to the communication pattern");
    }
  }

  // Each actuator's commands of the steps the measurement opened (lockstep), or of the
  // newest step (realtime), onto the agent's command topic: one frame for them all.
  void CommandSteps() {
    profile_.Switch(kComputing);
    const bool realtime = s_.launch.mode == LaunchOptions::TimeMode::kRealtime;
    const bool force = SecondsSince(clock_seen_) > 0.5 * s_.step_s;
    msg::CommandFrame frame;
    for (Actuator& a : actuators_) {
      const std::vector<agent::Command> commands =
          realtime ? a.CommandFreshest(clock_step_, force, s_.step_s, links_.down())
                   : a.CommandUpTo(clock_step_, s_.step_s, links_.down());
      for (const agent::Command& c : commands) {
        if (frame.control_node().size() == kMaxCommandsPerFrame) Write(&frame);
        frame.control_node().push_back(static_cast<int16_t>(a.index()));
        frame.step().push_back(c.step);
        frame.value().push_back(c.value);
        frame.oldest_sample_age_s().push_back(c.oldest_sample_age_s);
      }
    }
    if (!frame.control_node().empty()) Write(&frame);
  }

  void Write(msg::CommandFrame* frame) {
    profile_.Switch(kWritingCommands);
    command_->Write(*frame);
    frame->control_node().clear();
    frame->step().clear();
    frame->value().clear();
    frame->oldest_sample_age_s().clear();
    profile_.Switch(kComputing);
  }

  // The first step this agent hears of: past 0, it joins a run under way (a restarted
  // agent), and the steps before are past for it.
  void JoinIfFirst(long step) {
    if (heard_a_step_) return;
    heard_a_step_ = true;
    first_step_heard_ = std::max(0L, step);
    if (step <= 0) return;
    rejoining_ = s_.launch.strict();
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
    const bool policies = std::all_of(actuators_.begin(), actuators_.end(),
                                      [](const Actuator& a) { return a.has_policy(); });
    const bool pmus = !pmu_publishers_ || pmu_publishers_->Matched();
    // Both sides of every WAMS link: a writer that knows this reader before the reader knows
    // it sends samples the reader drops until discovery completes (seconds, not steps).
    const bool links = std::all_of(wams_.begin(), wams_.end(), [](const WamsReader& r) {
      return r.reader->matched() >= r.streams;
    });
    const bool commands = !command_ || command_->matched() >= 1;
    return policies && measurement_.matched() >= 1 && pmus && links && commands;
  }

  // What Ready() waits for, for the log.
  std::string Readiness() const {
    int policies = 0;
    for (const Actuator& a : actuators_) policies += a.has_policy();
    std::string out =
        "policies " + std::to_string(policies) + "/" + std::to_string(actuators_.size());
    out += ", measurement writer matched " + std::to_string(measurement_.matched());
    if (pmu_publishers_)
      out += std::string(", PMU frames' readers ") +
             (pmu_publishers_->Matched() ? "matched" : "not all matched");
    for (const WamsReader& r : wams_) {
      out += ", " + r.source + " streams matched " + std::to_string(r.reader->matched()) + "/" +
             std::to_string(r.streams);
    }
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

  // Fail for the input's sake: what came (a policy) is wrong, not the network.
  [[noreturn]] void Refuse(const std::string& message) {
    Announce(msg::kAgentFailed, message);
    status_.AwaitDelivery(comm::kLastStatusTimeout);
    throw InputError(spec_.name + ": " + message);
  }

  // PMU streams that went silent past their profile's deadline, in all.
  long PmuDeadlineMisses() const {
    long misses = 0;
    for (const WamsReader& r : wams_) {
      eprosima::fastdds::dds::RequestedDeadlineMissedStatus status;
      r.reader->get()->get_requested_deadline_missed_status(status);
      misses += status.total_count;
    }
    return misses;
  }

  nlohmann::json Report() {
    nlohmann::json actuators = nlohmann::json::array();
    for (const Actuator& a : actuators_) {
      actuators.push_back(ActuatorReport(a, s_.grid, s_.step_s, emulated_links_.get()));
    }
    nlohmann::json pmus = nlohmann::json::array();
    for (int g : spec_.pmu_generators) pmus.push_back(s_.grid.generators[g].id);
    const nlohmann::json report = {
        {"agent", spec_.name},
        {"run_end", reason_},
        {"pmus", pmus},
        {"actuators", actuators},
        {"pmu_to_actuator_latency_ms", latency_.Overall()},
        {"links_received", latency_.PerLink(s_.grid, emulated_links_.get())},
        {"pmu_deadline_misses", PmuDeadlineMisses()},
        {"payload_checks", checks_on_},
        {"refused", refused_.Json()},
        {"links_emulated_in_transport", emulated_links_ != nullptr},
        {"wams_areas", process::WamsAreas(s_, spec_)},
        {"step_profile", profile_.Json()},
        {"loop_wakeups", wakeups_},
        {"loop_wakeups_without_data", empty_wakeups_},
        {"messages_written", participant_.traffic().written},
        {"messages_taken", participant_.traffic().taken},
        {"peak_rss_kib", comm::Participant::PeakRssKib()}};
    return report;
  }

  // How long a PMU may stay behind the others before its link is down (LinkHealth): strict
  // lockstep never goes on without a sample.
  static double LinkPatience(const Scenario& s) {
    return s.launch.strict() ? std::numeric_limits<double>::infinity()
                             : s.launch.command_deadline_s;
  }

  // More commands than a frame holds (a lockstep catch-up) go in several frames.
  static constexpr std::size_t kMaxCommandsPerFrame = 256;

  const Scenario& s_;
  process::AgentSpec spec_;
  std::shared_ptr<comm::LinkEmulation> emulated_links_;  // the WAMS links in the transport, or null
  comm::Participant participant_;
  comm::ClockReader clock_;
  comm::PolicyReader policy_;
  comm::StatusWriter status_;
  comm::MeasurementReader measurement_;
  std::unique_ptr<PmuPublishers> pmu_publishers_;
  bool checks_on_ = process::PayloadChecksOn();
  process::RefusalCounts refused_;
  std::vector<WamsReader> wams_;
  std::unique_ptr<comm::CommandWriter> command_;
  std::vector<Actuator> actuators_;
  comm::DataWaiter waiter_;
  LinkHealth links_;
  LatencyLog latency_;
  process::StepProfile profile_;
  bool heard_a_step_ = false;
  long pmu_published_step_ = -1;  // the newest step whose PMU frames this agent sent
  // Strict lockstep, restarted: its actuators take the SGs' samples from the measurement
  // over the steps sent again (ReceiveMissedFrames).
  bool rejoining_ = false;
  long first_step_heard_ = 0;
  long replay_steps_ = process::RestartReplaySteps(s_);
  Clock::time_point clock_seen_;  // when the newest step's measurement arrived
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
