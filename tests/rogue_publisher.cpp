// A rogue participant for the payload checks' tests (tests/payload_launch_checks.py): joins
// a run's domain, plain or with an identity of a folder of `wadc security init`, and on
// every measurement publishes the bogus samples of the kinds asked for on the topics it can
// reach. Prints how many samples of each kind it wrote.
//   not_owned      area-3's command topic commands G1's exciter (area 1's)
//   other_area     each area's PMU topic carries another area's first SG
//   wrong_area     each area's PMU topic carries its own SGs under another area's id
//   out_of_window  commands and PMU frames of steps no process has made yet or long past
//                  (not t + 1: grid_sim may be there by the time it takes the command)
//   values         NaN and huge commands and PMU states, flagged valid
//   flood          each area's PMU frames of steps t-5..t-2 again, with other states
//   impersonation  area-1's command topic commands area 1's own nodes, with other values
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "comm/endpoints.hpp"
#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"
#include "core/stopwatch.hpp"
#include "process/roles.hpp"
#include "process/step_profile.hpp"

namespace wadc {
namespace {

// A state or command a real process sends moved by this much: enough to move the run.
constexpr double kOffset = 0.5;
// Keys of its own for its PMU frames: the real ones' instances keep their history.
constexpr int16_t kRogueStream = 999;

class Rogue {
 public:
  Rogue(const Scenario& s, int domain, const comm::SecureIdentity& id, std::set<std::string> kinds)
      : s_(s),
        kinds_(std::move(kinds)),
        participant_("rogue", domain, comm::RunProfileFiles(s), nullptr, id),
        measurement_(participant_, comm::topic::kMeasurement, comm::topic::kMeasurement),
        clock_(participant_, comm::topic::kClock, comm::topic::kClock) {
    waiter_.Attach(measurement_);
    waiter_.Attach(clock_);
    for (const process::AgentSpec& a : process::AllAgents(s)) {
      if (a.control_nodes.empty()) continue;
      agents_.push_back(a);
      Open(&commands_, a.name, comm::topic::CommandOf(a.name), comm::topic::kCommand);
    }
    for (const Area& a : s.grid.areas)
      Open(&pmus_, a.id, comm::topic::PmuOfArea(a.id), comm::kWamsProfile);
  }

  // Until grid_sim's clock says the run ended, a stop (SIGINT, SIGTERM: a secure run's
  // clock never reaches it), or `timeout_s`.
  void Run(double timeout_s) {
    const auto started = SteadyClock::now();
    while (SecondsSince(started) < timeout_s && !comm::StopRequested()) {
      waiter_.Wait(std::chrono::milliseconds(100));
      most_matched_ = std::max(most_matched_, Matched());
      for (const msg::SimClock& c : clock_.Take()) {
        if (c.phase() == msg::kRunFinished || c.phase() == msg::kRunAborted) return;
      }
      for (const msg::PlantMeasurement& m : measurement_.Take()) Attack(m);
    }
  }

  void Print() const {
    fmt::print("rogue: matched {} readers at most\n", most_matched_);
    for (const auto& [kind, n] : written_) fmt::print("rogue: {} {} samples\n", kind, n);
  }

 private:
  // A writer of `topic` where its permissions grant one (secure: its identity's topics).
  template <class Key, class Writer>
  void Open(std::map<Key, std::unique_ptr<Writer>>* writers, const Key& key,
            const std::string& topic, const std::string& profile) {
    try {
      writers->emplace(key, std::make_unique<Writer>(participant_, topic, profile));
    } catch (const std::runtime_error&) {
      fmt::print("rogue: may not write {}\n", topic);
    }
  }

  // The run's readers its writers reach.
  int Matched() const {
    int n = 0;
    for (const auto& [agent, writer] : commands_) n += writer->matched();
    for (const auto& [area, writer] : pmus_) n += writer->matched();
    return n;
  }

  bool Wants(const std::string& kind) const { return kinds_.count(kind) > 0; }

  void Attack(const msg::PlantMeasurement& m) {
    const long t = static_cast<long>(m.step());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (Wants("not_owned")) Command("not_owned", "area-3", 0, t, kOffset);
    if (Wants("impersonation")) {
      for (int l : agents_.front().control_nodes) Command("impersonation", "area-1", l, t, kOffset);
    }
    for (const process::AgentSpec& a : agents_) {
      const int l = a.control_nodes.front();
      if (Wants("out_of_window")) {
        for (long step : {t + 50, t + 1000, t - 5000})
          Command("out_of_window", a.name, l, step, 0.3);
      }
      if (Wants("values")) {
        Command("values", a.name, l, t, nan);
        Command("values", a.name, l, t, 1e4);
      }
    }
    for (const Area& area : s_.grid.areas) {
      const std::vector<int> own = process::AreaAgentSpec(s_, area.id).pmu_generators;
      const Area& other = area.id == s_.grid.areas.front().id ? s_.grid.areas[1] : s_.grid.areas[0];
      const int other_sg = process::AreaAgentSpec(s_, other.id).pmu_generators.front();
      if (Wants("other_area")) Pmu("other_area", area.id, area.id, {other_sg}, m, t, kOffset);
      if (Wants("wrong_area")) Pmu("wrong_area", area.id, other.id, own, m, t, kOffset);
      if (Wants("out_of_window")) {
        for (long step : {t + 500, t - 5000})
          Pmu("out_of_window", area.id, area.id, own, m, step, 0);
      }
      if (Wants("values")) {
        Pmu("values", area.id, area.id, own, m, t, nan);
        Pmu("values", area.id, area.id, own, m, t, 1e4);
      }
      if (Wants("flood")) {
        for (long step = t - 5; step <= t - 2; ++step)
          Pmu("flood", area.id, area.id, own, m, step, kOffset);
      }
    }
  }

  void Command(const std::string& kind, const std::string& agent, int node, long step,
               double value) {
    msg::CommandFrame f;
    f.control_node().push_back(static_cast<int16_t>(node));
    f.step().push_back(step);
    f.value().push_back(value);
    f.oldest_sample_age_s().push_back(0.0);
    const auto writer = commands_.find(agent);
    if (writer == commands_.end()) return;
    writer->second->Write(f);
    ++written_[kind];
  }

  // A frame on area `topic_area`'s topic saying area `area_id`, of these SGs' states of the
  // measurement plus `offset` (NaN: all NaN), stamped step `step`.
  void Pmu(const std::string& kind, int topic_area, int area_id, const std::vector<int>& sgs,
           const msg::PlantMeasurement& m, long step, double offset) {
    if (step < 0 && kind != "out_of_window") return;
    msg::PmuFrame f;
    f.stream(kRogueStream);
    f.area(static_cast<int16_t>(area_id));
    f.step(step);
    f.source_time_s(static_cast<double>(step) * s_.step_s);
    for (int g : sgs) {
      f.generators().push_back(static_cast<int16_t>(g));
      for (int q = 0; q < 4; ++q) f.state().push_back(m.wadc_state()[4 * g + q] + offset);
      f.bus_frequency_hz().push_back(m.bus_frequency_hz()[g]);
      f.valid().push_back(true);
    }
    f.wall_time_s(process::UnixSeconds());
    const auto writer = pmus_.find(topic_area);
    if (writer == pmus_.end()) return;
    writer->second->Write(f);
    ++written_[kind];
  }

  const Scenario& s_;
  std::set<std::string> kinds_;
  comm::Participant participant_;
  comm::MeasurementReader measurement_;
  comm::ClockReader clock_;
  comm::DataWaiter waiter_;
  std::vector<process::AgentSpec> agents_;  // those with control nodes, AllAgents' order
  std::map<std::string, std::unique_ptr<comm::CommandWriter>> commands_;
  std::map<int, std::unique_ptr<comm::PmuWriter>> pmus_;
  std::map<std::string, long> written_;
  int most_matched_ = 0;
};

}  // namespace
}  // namespace wadc

int main(int argc, char** argv) {
  CLI::App app("rogue participant for the payload checks' tests");
  std::string scenario, secure, identity;
  int domain = 0;
  double timeout_s = 60.0;
  std::vector<std::string> kinds;
  app.add_option("scenario", scenario)->required();
  app.add_option("--domain", domain)->required();
  app.add_option("--kinds", kinds)->required()->delimiter(',');
  app.add_option("--secure", secure, "a `wadc security init` folder (default: plain)");
  app.add_option("--identity", identity, "its identity there (default: rogue)");
  app.add_option("--timeout", timeout_s);
  CLI11_PARSE(app, argc, argv);
  wadc::comm::InstallStopHandlers();
  const wadc::Scenario s = wadc::comm::LoadRunScenario(scenario);
  wadc::Rogue rogue(s, domain, {secure, identity}, {kinds.begin(), kinds.end()});
  fmt::print("rogue: on domain {}\n", domain);
  std::fflush(stdout);
  rogue.Run(timeout_s);
  rogue.Print();
  return 0;
}
