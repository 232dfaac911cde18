#include "comm/agent_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <nlohmann/json.hpp>

#include "comm/endpoints.hpp"
#include "comm/link_emulation.hpp"
#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"
#include "core/error.hpp"
#include "core/machine_model.hpp"
#include "core/percentile.hpp"
#include "core/structured_gain.hpp"
#include "core/wams_channel.hpp"

namespace wadc::comm {
namespace {

using Clock = std::chrono::steady_clock;
using process::AgentSpec;

// Seconds of the system clock, the one every process on a host shares.
double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

constexpr int kStates = kWadcStatesPerGenerator;
constexpr std::size_t kLatencySamples = 200000;  // the first ones: a bounded report

// The PMUs of some SGs: each samples its SG's states from the plant's measurement and sends
// them over its own WAMS link (its own writer, with its link's profile).
class PmuPublishers {
 public:
  PmuPublishers(DdsNode& dds, const Scenario& s, const std::vector<int>& generators) : s_(s) {
    const WamsProfiles profiles = ReadWamsProfiles(LinkProfileFile(s), s.grid);
    for (int g : generators) {
      generators_.push_back(g);
      writers_.push_back(std::make_unique<PmuWriter>(dds, topic::kPmu, profiles.profile_names[g]));
    }
  }

  void Publish(const msg::PlantMeasurement& m) {
    for (std::size_t k = 0; k < generators_.size(); ++k) {
      const int g = generators_[k];
      msg::PmuSample sample;
      sample.generator(static_cast<int16_t>(g));
      sample.area(static_cast<int16_t>(s_.grid.AreaOfGenerator(g)));
      sample.step(m.step());
      sample.source_time_s(m.time_s());
      bool valid = true;
      for (int q = 0; q < kStates; ++q) {
        sample.state()[q] = m.wadc_state()[kStates * g + q];
        valid = valid && std::isfinite(sample.state()[q]);
      }
      sample.bus_frequency_hz(m.bus_frequency_hz()[g]);
      sample.quality(valid ? msg::kSampleValid : msg::kSampleInvalid);
      sample.wall_time_s(WallSeconds());
      writers_[k]->Write(sample);
    }
  }

  // Every actuator process has matched every PMU link.
  bool Matched(int readers) const {
    return std::all_of(writers_.begin(), writers_.end(),
                       [readers](const auto& w) { return w->matched() >= readers; });
  }

 private:
  const Scenario& s_;
  std::vector<int> generators_;
  std::vector<std::unique_ptr<PmuWriter>> writers_;
};

// What one link did at one actuator, for the run's summary.
struct LinkRecord {
  long used = 0;          // steps the actuator used this link's state
  long down = 0;          // of those, steps it went on without this step's sample: the link
                          // was down, the sample was skipped, or (realtime) half a step passed
  long aged = 0;          // of those, steps with a received state (the ages below)
  double age_sum_s = 0.0;
  double age_min_s = std::numeric_limits<double>::infinity();
  double age_max_s = 0.0;
};

// One control node: its WAMS receiver (core's NodeChannel), its row of K, its next step.
class Actuator {
 public:
  // `newest`: the links' delays are in the transport (the model's are zero), so the node
  // commands from the newest sample of each link instead of that of step t - h_i.
  Actuator(ControlNode node, int index, const ChannelModel& model, int num_generators, bool newest)
      : index_(index), channel_(std::move(node), index, model, num_generators),
        links_(num_generators), newest_(newest) {}

  void Receive(const msg::PmuSample& p) {
    Eigen::Vector4d x;
    for (int q = 0; q < kStates; ++q) x(q) = p.state()[q];
    if (p.quality() != msg::kSampleValid) x.setConstant(std::nan(""));  // dropped at Advance
    channel_.Receive(p.generator(), static_cast<long>(p.step()), x);
  }

  // Its own SG's states straight from the plant's measurement, with no link between: the
  // model's own state is undelayed, and a transport that delays every datagram of a link
  // cannot spare one receiver in the process.
  void ReceiveOwn(const msg::PlantMeasurement& m) {
    const int g = channel_.node().generator;
    if (g < 0 || kStates * (g + 1) > static_cast<int>(m.wadc_state().size())) return;
    channel_.Receive(g, static_cast<long>(m.step()),
                     Eigen::Map<const Eigen::Vector4d>(m.wadc_state().data() + kStates * g));
  }

  void SetPolicy(const msg::Policy& p) {
    const auto& row = p.gain_row();
    if (static_cast<int>(row.size()) != channel_.held().size()) {
      throw InputError("policy for " + channel_.node().id + ": " + std::to_string(row.size()) +
                       " gains, expected " + std::to_string(channel_.held().size()));
    }
    gain_row_ = Eigen::Map<const Eigen::RowVectorXd>(row.data(), static_cast<int>(row.size()));
    if (!gain_row_.allFinite()) {
      throw InputError("policy for " + channel_.node().id + ": a gain is not finite");
    }
    version_ = p.version();
    used_.clear();  // the links this row needs
    for (int i = 0; i < static_cast<int>(links_.size()); ++i) {
      if (!gain_row_.segment<kStates>(kStates * i).isZero(0.0)) used_.push_back(i);
    }
  }

  bool has_policy() const { return version_ > 0; }
  unsigned version() const { return version_; }
  int index() const { return index_; }

  // Joining a run already at step t0 (a restarted agent).
  void StartAt(long t0) {
    next_step_ = t0;
    channel_.StartAt(t0);
  }

  // Realtime: the command of step t from the freshest states held, once its samples are
  // in or `force` (half a step has passed); steps it fell behind on are skipped.
  void CommandFreshest(long t, bool force, double step_s, const std::vector<bool>& link_down,
                       CommandWriter& writer) {
    if (next_step_ > t) return;
    next_step_ = t;
    CommandUpTo(t, step_s, force ? std::vector<bool>(link_down.size(), true) : link_down, writer);
  }

  // Commands every step up to `clock_step` whose samples have all arrived; a link that is
  // down (its PMU silent) is not waited for: the node holds its last state.
  void CommandUpTo(long clock_step, double step_s, const std::vector<bool>& link_down,
                   CommandWriter& writer) {
    while (next_step_ <= clock_step && Complete(next_step_, link_down)) {
      for (int i : used_) links_[i].down += !Fresh(i, next_step_);
      if (newest_) {
        channel_.AdvanceToNewest(next_step_);
      } else {
        channel_.Advance(next_step_);
      }
      msg::ActuatorCommand c;
      c.node(static_cast<int16_t>(index_));
      c.step(next_step_);
      c.value(ControlInput(gain_row_, channel_));
      c.oldest_sample_age_s(Record(next_step_, step_s));
      writer.Write(c);
      ++next_step_;
    }
  }

  // What keeps the next step's command back, for the log; empty when nothing does.
  std::string Blocker(long clock_step) const {
    if (next_step_ > clock_step) return "";
    for (int i : used_) {
      if (!channel_.HasArrived(i, next_step_)) {
        return channel_.node().id + " step " + std::to_string(next_step_) + " waits for SG " +
               std::to_string(i) + "'s sample of step " +
               std::to_string(next_step_ - channel_.DelaySteps(i));
      }
    }
    return "";
  }

  // `transport`: the links emulated there, whose delays the channel model does not hold.
  nlohmann::json Report(const Case& c, double step_s, const LinkEmulation* transport) const {
    nlohmann::json links = nlohmann::json::array();
    for (int i : used_) {
      const LinkRecord& r = links_[i];
      const bool own = i == channel_.node().generator;
      links.push_back({{"generator", c.generators[i].id},
                       {"delay_s", transport && !own ? transport->delay_s(i)
                                                     : channel_.DelaySteps(i) * step_s},
                       {"packets_lost", transport && !own ? transport->counts()[i].dropped
                                                          : channel_.LostPackets(i)},
                       {"steps_used", r.used},
                       {"steps_link_down", r.down},
                       {"mean_age_s", r.aged > 0 ? r.age_sum_s / r.aged : 0.0},
                       {"min_age_s", r.aged > 0 ? r.age_min_s : 0.0},
                       {"max_age_s", r.age_max_s}});
    }
    return {{"node", channel_.node().id}, {"policy_version", version_},
            {"steps_commanded", next_step_}, {"links", links}};
  }

 private:
  // Whether SG i's link has brought what step t would use.
  bool Fresh(int i, long t) const {
    return newest_ ? channel_.HasNewer(i) : channel_.HasArrived(i, t);
  }

  bool Complete(long t, const std::vector<bool>& link_down) const {
    return std::all_of(used_.begin(), used_.end(), [&](int i) {
      return link_down[i] || Fresh(i, t) || (!newest_ && channel_.WasSkipped(i, t));
    });
  }

  // The age of each used link's state at step t; returns the oldest.
  double Record(long t, double step_s) {
    double oldest = 0.0;
    for (int i : used_) {
      LinkRecord& r = links_[i];
      const long held = channel_.HeldStep(i);
      ++r.used;
      if (held < 0) continue;  // nothing received yet: the operating point, no sample's age
      const double age = static_cast<double>(t - held) * step_s;
      ++r.aged;
      r.age_sum_s += age;
      r.age_min_s = std::min(r.age_min_s, age);
      r.age_max_s = std::max(r.age_max_s, age);
      oldest = std::max(oldest, age);
    }
    return oldest;
  }

  int index_;
  NodeChannel channel_;
  Eigen::RowVectorXd gain_row_;
  unsigned version_ = 0;
  std::vector<int> used_;
  std::vector<LinkRecord> links_;
  bool newest_;
  long next_step_ = 0;
};


// The agent's loop: PMUs forward measurements, actuators command each step the clock has
// opened once their samples are complete; the status topic tells grid_sim when it is ready.
class AgentNode {
 public:
  AgentNode(const Scenario& s, const AgentSpec& spec)
      : s_(s),
        spec_(spec),
        emulated_links_(spec.control_nodes.empty() ? nullptr : TransportLinks(s)),
        dds_(spec.name, s.launch.domain_id, RunProfileFiles(s), emulated_links_),
        clock_(dds_, topic::kClock, topic::kClock),
        policy_(dds_, topic::kPolicy, topic::kPolicy),
        status_(dds_, topic::kStatus, topic::kStatus) {
    waiter_.Attach(clock_);
    waiter_.Attach(policy_);
    if (!spec.pmu_generators.empty()) {
      measurement_ = std::make_unique<MeasurementReader>(dds_, topic::kMeasurement, topic::kMeasurement);
      pmus_ = std::make_unique<PmuPublishers>(dds_, s, spec.pmu_generators);
      waiter_.Attach(*measurement_);
    }
    if (!spec.control_nodes.empty()) {
      pmu_ = std::make_unique<PmuReader>(dds_, topic::kPmu, kWamsProfile);
      command_ = std::make_unique<CommandWriter>(dds_, topic::kCommand, topic::kCommand);
      waiter_.Attach(*pmu_);
      const std::vector<ControlNode> nodes = ControlNodes(s.grid, true);
      const int ng = static_cast<int>(s.grid.generators.size());
      // Links emulated in the transport deliver each sample when its delay has passed.
      const ChannelModel channel = emulated_links_ ? IdealChannel(ng) : s.channel;
      for (int l : spec.control_nodes) actuators_.emplace_back(nodes[l], l, channel, ng, emulated_links_ != nullptr);
      link_latency_ms_.resize(ng);
      newest_.assign(ng, -1);
      behind_since_.assign(ng, std::nullopt);
      link_down_.assign(ng, false);
    }
  }

  void Run(const std::string& run_dir) {
    const double silence_s = std::max(10.0, 10.0 * s_.launch.command_deadline_s);
    auto last_heard = Clock::now();
    const auto started = Clock::now();
    while (!finished_) {
      const bool woke = waiter_.Wait(std::chrono::milliseconds(200));
      if (woke) last_heard = Clock::now();
      const long taken = dds_.traffic().taken;
      Serve();
      wakeups_ += woke;
      empty_wakeups_ += woke && dds_.traffic().taken == taken;
      const double quiet_s = std::chrono::duration<double>(Clock::now() - last_heard).count();
      const double waited_s = std::chrono::duration<double>(Clock::now() - started).count();
      if (!announced_ && waited_s > next_report_s_) {
        next_report_s_ += 5.0;
        spdlog::info("{}: waiting to be ready: {}", spec_.name, Readiness());
      }
      if (!running_ && waited_s > s_.launch.startup_timeout_s) {
        Fail("grid_sim did not start the run within startup_timeout_s = " +
             std::to_string(s_.launch.startup_timeout_s) + " s");
      }
      if (running_ && !woke) {
        for (const Actuator& a : actuators_) {
          const std::string b = a.Blocker(clock_step_);
          if (!b.empty()) spdlog::warn("{}: {}", spec_.name, b);
        }
      }
      if (StopRequested()) {
        reason_ = "stopped by a signal";
        break;
      }
      if (running_ && quiet_s > silence_s) {
        Fail("nothing heard from grid_sim for " + std::to_string(silence_s) + " s");
      }
    }
    WriteReport(run_dir);
    Announce(msg::kAgentDone, reason_);
  }

 private:
  void Serve() {
    for (const msg::SimClock& c : clock_.Take()) OnClock(c);
    for (const msg::Policy& p : policy_.Take()) {
      for (Actuator& a : actuators_) {
        if (a.index() == p.node()) a.SetPolicy(p);
      }
    }
    if (measurement_) {
      for (const msg::PlantMeasurement& m : measurement_->Take()) {
        JoinAt(m.step());
        pmus_->Publish(m);
        if (emulated_links_) {
          for (Actuator& a : actuators_) a.ReceiveOwn(m);
        }
      }
    }
    if (pmu_) {
      for (const msg::PmuSample& p : pmu_->Take()) {
        if (!measurement_) JoinAt(p.step());
        for (Actuator& a : actuators_) a.Receive(p);
        MarkAlive(p.generator(), p.step());
        std::vector<double>& latency = link_latency_ms_[p.generator()];
        if (latency.size() < kLatencySamples) latency.push_back(1e3 * (WallSeconds() - p.wall_time_s()));
      }
      CheckLinks();
    }
    if (!announced_ && Ready()) {
      Announce(msg::kAgentReady, "");
      announced_ = true;
    }
    if (announced_ && running_) {
      if (s_.launch.mode == LaunchOptions::TimeMode::kRealtime) {
        const bool force = std::chrono::duration<double>(Clock::now() - clock_seen_).count() >
                           0.5 * s_.step_s;
        for (Actuator& a : actuators_) {
          a.CommandFreshest(clock_step_, force, s_.step_s, link_down_, *command_);
        }
      } else {
        for (Actuator& a : actuators_) a.CommandUpTo(clock_step_, s_.step_s, link_down_, *command_);
      }
    }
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

  void JoinAt(long step) {
    if (!joining_) return;
    joining_ = false;
    for (Actuator& a : actuators_) a.StartAt(step);
    spdlog::warn("{}: joined the run at step {}", spec_.name, step);
  }

  void MarkAlive(int generator, long step) {
    newest_[generator] = std::max<long>(newest_[generator], step);
    newest_any_ = std::max(newest_any_, step);
    if (link_down_[generator] && newest_[generator] >= newest_any_) {
      link_down_[generator] = false;
      spdlog::info("{}: the link of SG {} is back", spec_.name, generator);
    }
  }

  // A PMU that stays behind the others for half the command deadline is down: grid_sim must
  // not see this node miss its deadline because another process died. (A stall of the whole
  // run, with no newer sample from anyone, takes no link down.)
  void CheckLinks() {
    const auto now = Clock::now();
    for (std::size_t g = 0; g < newest_.size(); ++g) {
      if (newest_[g] >= newest_any_) {
        behind_since_[g].reset();
        continue;
      }
      if (!behind_since_[g]) behind_since_[g] = now;
      const double behind_s = std::chrono::duration<double>(now - *behind_since_[g]).count();
      if (!link_down_[g] && behind_s > 0.5 * s_.launch.command_deadline_s) {
        link_down_[g] = true;
        spdlog::warn("{}: SG {}'s PMU is {:.2f} s behind the others: link down, holding its "
                     "last state", spec_.name, g, behind_s);
      }
    }
  }

  // Policy rows for every actuator, and every endpoint grid_sim's step needs is matched.
  bool Ready() const {
    const int actuator_processes = s_.launch.area_agents + s_.launch.vsc_agents;
    const bool policies = std::all_of(actuators_.begin(), actuators_.end(),
                                      [](const Actuator& a) { return a.has_policy(); });
    const bool pmus = !pmus_ || (measurement_->matched() >= 1 && pmus_->Matched(actuator_processes));
    // Both sides of every WAMS link: a writer that knows this reader before the reader knows
    // it sends samples the reader drops until discovery completes (seconds, not steps).
    const int pmu_links = static_cast<int>(s_.grid.generators.size());
    const bool links = !pmu_ || pmu_->matched() >= pmu_links;
    const bool commands = !command_ || command_->matched() >= 1;
    return policies && pmus && links && commands;
  }

  // What Ready() waits for, for the log.
  std::string Readiness() const {
    int policies = 0;
    for (const Actuator& a : actuators_) policies += a.has_policy();
    std::string out = "policies " + std::to_string(policies) + "/" + std::to_string(actuators_.size());
    if (pmus_) out += ", measurement readers matched " + std::to_string(measurement_->matched());
    if (pmu_) out += ", PMU links matched " + std::to_string(pmu_->matched());
    if (command_) out += ", command writer matched " + std::to_string(command_->matched());
    return out;
  }

  void Announce(msg::AgentState state, const std::string& message) {
    msg::AgentStatus st;
    st.agent(spec_.name);
    st.state(state);
    st.policy_version(actuators_.empty() ? 0u : actuators_.front().version());
    st.message(message);
    status_.Write(st);
  }

  [[noreturn]] void Fail(const std::string& message) {
    Announce(msg::kAgentFailed, message);
    status_.AwaitDelivery(kLastStatusTimeout);
    throw SolverError(spec_.name + ": " + message);
  }

  // Per SG link received: the wall-clock time from the PMU's send to this process's take
  // (the transport's emulated delay included), and what the emulation did.
  nlohmann::json LinkLatencies() const {
    nlohmann::json out = nlohmann::json::array();
    const std::vector<LinkEmulation::LinkCount> counts =
        emulated_links_ ? emulated_links_->counts() : std::vector<LinkEmulation::LinkCount>{};
    for (std::size_t g = 0; g < link_latency_ms_.size(); ++g) {
      const std::vector<double>& l = link_latency_ms_[g];
      if (l.empty()) continue;
      nlohmann::json link = {{"generator", s_.grid.generators[g].id}, {"samples", l.size()},
                             {"min_ms", *std::min_element(l.begin(), l.end())},
                             {"p50_ms", Percentile(l, 0.5)}, {"p99_ms", Percentile(l, 0.99)}};
      if (emulated_links_) {
        link["emulated_delay_s"] = emulated_links_->delay_s(static_cast<int>(g));
        link["emulated_loss"] = emulated_links_->loss(static_cast<int>(g));
        link["datagrams_delayed"] = counts[g].delayed;
        link["datagrams_dropped"] = counts[g].dropped;
      }
      out.push_back(link);
    }
    return out;
  }

  // PMU instances (SG links) that went silent past their profile's deadline, in all.
  long PmuDeadlineMisses() const {
    if (!pmu_) return 0;
    eprosima::fastdds::dds::RequestedDeadlineMissedStatus status;
    pmu_->get()->get_requested_deadline_missed_status(status);
    return status.total_count;
  }

  void WriteReport(const std::string& run_dir) {
    nlohmann::json actuators = nlohmann::json::array();
    for (const Actuator& a : actuators_) actuators.push_back(a.Report(s_.grid, s_.step_s, emulated_links_.get()));
    nlohmann::json pmus = nlohmann::json::array();
    for (int g : spec_.pmu_generators) pmus.push_back(s_.grid.generators[g].id);
    std::vector<double> latency_ms;
    for (const std::vector<double>& l : link_latency_ms_) latency_ms.insert(latency_ms.end(), l.begin(), l.end());
    const nlohmann::json report = {{"agent", spec_.name}, {"run_end", reason_},
                                   {"pmus", pmus}, {"actuators", actuators},
                                   {"pmu_to_actuator_latency_ms",
                                    {{"p50", Percentile(latency_ms, 0.5)},
                                     {"p99", Percentile(latency_ms, 0.99)},
                                     {"samples", latency_ms.size()}}},
                                   {"links_received", LinkLatencies()},
                                   {"pmu_deadline_misses", PmuDeadlineMisses()},
                                   {"links_emulated_in_transport", emulated_links_ != nullptr},
                                   {"loop_wakeups", wakeups_},
                                   {"loop_wakeups_without_data", empty_wakeups_},
                                   {"messages_written", dds_.traffic().written},
                                   {"messages_taken", dds_.traffic().taken},
                                   {"peak_rss_kib", DdsNode::PeakRssKib()}};
    std::ofstream(run_dir + "/" + spec_.name + ".json") << report.dump(2) << "\n";
  }

  const Scenario& s_;
  AgentSpec spec_;
  std::shared_ptr<LinkEmulation> emulated_links_;  // the WAMS links in the transport, or null
  DdsNode dds_;
  ClockReader clock_;
  PolicyReader policy_;
  StatusWriter status_;
  std::unique_ptr<MeasurementReader> measurement_;
  std::unique_ptr<PmuPublishers> pmus_;
  std::unique_ptr<PmuReader> pmu_;
  std::unique_ptr<CommandWriter> command_;
  std::vector<Actuator> actuators_;
  DataWaiter waiter_;
  std::vector<long> newest_;  // per SG: the newest step received
  long newest_any_ = -1;
  std::vector<std::optional<Clock::time_point>> behind_since_;
  std::vector<bool> link_down_;
  bool joining_ = false;
  Clock::time_point clock_seen_;     // when the clock's newest step arrived
  std::vector<std::vector<double>> link_latency_ms_;  // per SG, per sample: wall-clock transport time
  bool announced_ = false;
  long wakeups_ = 0;        // the loop's: what a step costs in context switches
  long empty_wakeups_ = 0;  // of those, with nothing to take
  double next_report_s_ = 5.0;
  bool running_ = false;
  bool finished_ = false;
  long clock_step_ = -1;
  std::string reason_;
};

}  // namespace

void RunAgent(const Scenario& s, const AgentSpec& spec, const std::string& run_dir) {
  AgentNode node(s, spec);
  node.Run(run_dir);
}

}  // namespace wadc::comm
