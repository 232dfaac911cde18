#include "core/simulation/scenario.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include "core/analysis/power_flow.hpp"
#include "core/control/structured_gain.hpp"
#include "core/control_step.hpp"
#include "core/error.hpp"
#include "core/models/network.hpp"

namespace wadc {
namespace {

constexpr double kForever = std::numeric_limits<double>::infinity();

int GeneratorOf(const Case& c, const YamlNode& n, const std::string& key) {
  const std::string id = n.String(key);
  const int g = c.GeneratorIndex(id);
  if (g < 0) n.Fail(key, "unknown generator '" + id + "'");
  return g;
}

int VscOf(const Case& c, const YamlNode& n) {
  const std::string id = n.String("vsc");
  const int v = c.VscIndex(id);
  if (v < 0) n.Fail("vsc", "unknown VSC '" + id + "'");
  return v;
}

int BusOf(const Case& c, const YamlNode& n, const std::string& key) {
  const int id = n.Integer(key);
  const int b = c.BusIndex(id);
  if (b < 0) n.Fail(key, "unknown bus " + std::to_string(id));
  return b;
}

std::vector<int> BranchesOf(const Case& c, const YamlNode& n, const std::string& key) {
  std::vector<int> out;
  for (const YamlNode& b : n.Sequence(key)) {
    b.ExpectOnly({"from", "to", "circuit"});
    const int k = c.BranchIndex(b.Integer("from"), b.Integer("to"), b.Integer("circuit", 1));
    if (k < 0) b.Fail("no such branch in " + c.source_file);
    out.push_back(k);
  }
  return out;
}

double StartTime(const YamlNode& n, double horizon) {
  const double t = n.NonNegativeNumber("start_s", 0.0);
  if (t > horizon) n.Fail("start_s", "after the horizon");
  return t;
}

double EndTime(const YamlNode& n, double start) {
  if (!n.Has("duration_s")) return kForever;
  const double d = n.PositiveNumber("duration_s");
  return start + d;
}

std::vector<int> GeneratorList(const Case& c, const YamlNode& n) {
  std::vector<int> out;
  const YamlNode list = n["generators"];
  if (list.IsScalar() && list.String() == "all") {
    for (int g = 0; g < static_cast<int>(c.generators.size()); ++g) out.push_back(g);
    return out;
  }
  for (const YamlNode& id : list.Elements()) {
    const int g = c.GeneratorIndex(id.String());
    if (g < 0) id.Fail("unknown generator '" + id.String() + "'");
    out.push_back(g);
  }
  return out;
}

// Random or fixed one-step impulses on every listed generator: the paper's training
// disturbance ("random impulse inputs applied to all generators").
void AddImpulse(const Scenario& s, const YamlNode& n, std::mt19937_64& rng,
                DisturbanceSchedule* out) {
  n.ExpectOnly({"type", "channel", "generators", "amplitude", "random", "start_s"});
  const std::string channel = n.String("channel");
  const double amplitude = n.Number("amplitude");
  const bool random = n.Bool("random", false);
  const double start = StartTime(n, s.horizon_s);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int g : GeneratorList(s.grid, n)) {
    const double value = random ? amplitude * normal(rng) : amplitude;
    if (channel == "speed") {
      out->kicks.push_back({g, value, start});
    } else if (channel == "exciter" || channel == "mechanical") {
      const auto ch = channel == "exciter" ? InputPulse::Channel::kExciterReference
                                           : InputPulse::Channel::kMechanicalPower;
      out->pulses.push_back({ch, g, value, start, start + s.step_s});
    } else {
      n.Fail("channel", "expected exciter, mechanical or speed, got '" + channel + "'");
    }
  }
}

void AddDisturbance(const Scenario& s, const YamlNode& n, std::mt19937_64& rng,
                    DisturbanceSchedule* out) {
  const Case& c = s.grid;
  const std::string type = n.String("type");
  if (type == "impulse") {
    AddImpulse(s, n, rng, out);
  } else if (type == "mechanical_power") {
    n.ExpectOnly({"type", "generator", "delta_pu", "start_s", "duration_s"});
    const double start = StartTime(n, s.horizon_s);
    out->pulses.push_back({InputPulse::Channel::kMechanicalPower, GeneratorOf(c, n, "generator"),
                           n.Number("delta_pu"), start, EndTime(n, start)});
  } else if (type == "vsc_power") {
    n.ExpectOnly({"type", "vsc", "percent", "start_s", "duration_s"});
    const int v = VscOf(c, n);
    const double start = StartTime(n, s.horizon_s);
    out->pulses.push_back({InputPulse::Channel::kVscActivePower, v,
                           c.vscs[v].p0 * n.Number("percent") / 100.0, start, EndTime(n, start)});
  } else if (type == "vsc_reactive_power") {
    n.ExpectOnly({"type", "vsc", "delta_pu", "start_s", "duration_s"});
    const int v = VscOf(c, n);
    const double start = StartTime(n, s.horizon_s);
    out->pulses.push_back({InputPulse::Channel::kVscReactivePower, v, n.Number("delta_pu"), start,
                           EndTime(n, start)});
  } else if (type == "load_step") {
    n.ExpectOnly({"type", "bus", "delta_p", "delta_q", "start_s", "duration_s"});
    const int b = BusOf(c, n, "bus");
    const double start = StartTime(n, s.horizon_s);
    const double v2 = s.power_flow.vm(b) * s.power_flow.vm(b);
    // Loads are constant admittances in the dynamics: the step is one at the PF voltage.
    const std::complex<double> dy(n.Number("delta_p") / v2, -n.Number("delta_q", 0.0) / v2);
    out->network_events.push_back({start, EndTime(n, start), {}, {{b, dy}}});
  } else if (type == "fault") {
    n.ExpectOnly({"type", "bus", "start_s", "clear_s", "reactance_pu", "trip"});
    const int b = BusOf(c, n, "bus");
    const double start = StartTime(n, s.horizon_s);
    const double clear = n.Number("clear_s");
    if (!(clear > start)) n.Fail("clear_s", "expected clear_s > start_s");
    const double x_fault = n.PositiveNumber("reactance_pu");
    out->network_events.push_back(
        {start, clear, {}, {{b, std::complex<double>(0.0, -1.0 / x_fault)}}});
    if (n.Has("trip")) {
      out->network_events.push_back({clear, kForever, BranchesOf(c, n, "trip"), {}});
    }
  } else if (type == "line_outage") {
    n.ExpectOnly({"type", "branches", "start_s", "duration_s"});
    const double start = StartTime(n, s.horizon_s);
    out->network_events.push_back({start, EndTime(n, start), BranchesOf(c, n, "branches"), {}});
  } else {
    n.Fail("type",
           "expected impulse, mechanical_power, vsc_power, vsc_reactive_power, load_step, fault "
           "or line_outage, got '" +
               type + "'");
  }
}

// channel: {max_delay_s: 0.1, loss: 0.05, seed: 3}: h_i ~ U[0, max] per SG, or
// {delays_s: [...one per SG...], loss: ...} fixed ones; {qos: FILE} names the links' Fast DDS
// profiles instead. Only specified here: the draw is DrawChannel's.
void ParseChannel(const YamlNode& n, Scenario* s) {
  s->has_channel = true;
  ChannelSpec& spec = s->channel;
  if (n.Has("qos")) {
    n.ExpectOnly({"qos"});
    spec.qos_file = PathBeside(s->file, n.String("qos"));
    return;
  }
  n.ExpectOnly({"max_delay_s", "delays_s", "loss", "loss_model", "seed"});
  const int ng = static_cast<int>(s->grid.generators.size());
  const double loss = n.NonNegativeNumber("loss", 0.0);
  if (loss >= 1.0) n.Fail("loss", "expected a probability in [0, 1)");
  const int seed = n.Integer("seed", static_cast<int>(s->seed));
  if (seed < 0) n.Fail("seed", "expected a non-negative integer");
  spec.seed = static_cast<std::uint64_t>(seed);
  if (n.Has("delays_s") == n.Has("max_delay_s")) {
    n.Fail("expected either max_delay_s or delays_s");
  }
  const std::string bound = fmt::format("expected a delay in [0, {:g}] s", kMaxLinkDelayS);
  if (n.Has("max_delay_s")) {
    const double max_delay = n.NonNegativeNumber("max_delay_s", 0.0);
    if (max_delay > kMaxLinkDelayS) {
      n.Fail("max_delay_s", fmt::format("expected a delay of at most {:g} s", kMaxLinkDelayS));
    }
    spec.links.assign(ng, {0.0, max_delay, loss});
  } else {
    const auto delays = n.Sequence("delays_s");
    if (static_cast<int>(delays.size()) != ng) {
      n.Fail("delays_s", "expected one delay per SG (" + std::to_string(ng) + ")");
    }
    for (const YamlNode& d : delays) {
      const double h = d.Number();
      if (!(h >= 0.0 && h <= kMaxLinkDelayS)) d.Fail(bound);
      spec.links.push_back({h, h, loss});
    }
  }
  const std::string loss_model = n.String("loss_model", "link");
  if (loss_model != "link" && loss_model != "slot") n.Fail("loss_model", "expected link or slot");
  spec.slot_losses = loss_model == "slot";
}

// operating_point: {vsc_power_percent: [...], branches_out: [{from, to, circuit}, ...]}: the
// VSCs' scheduled powers and the lines in service before the power flow.
void ParseOperatingPoint(const YamlNode& op, Scenario* s) {
  op.ExpectOnly({"vsc_power_percent", "branches_out"});
  if (!op.Has("vsc_power_percent") && !op.Has("branches_out")) {
    op.Fail("expected vsc_power_percent or branches_out");
  }
  if (op.Has("vsc_power_percent")) {
    const auto pct = op.Sequence("vsc_power_percent");
    if (pct.size() != s->grid.vscs.size()) {
      op.Fail("vsc_power_percent",
              "expected one value per VSC (" + std::to_string(s->grid.vscs.size()) + ")");
    }
    for (std::size_t v = 0; v < pct.size(); ++v) {
      s->vsc_power_percent.push_back(pct[v].Number());
      Vsc& vsc = s->grid.vscs[v];
      vsc.p0 *= 1.0 + s->vsc_power_percent.back() / 100.0;
      if (std::hypot(vsc.p0, vsc.q0) > vsc.rating) {
        pct[v].Fail("VSC " + vsc.id + " would inject " + std::to_string(vsc.p0) +
                    " pu, beyond its rating " + std::to_string(vsc.rating) + " pu");
      }
    }
  }
  if (!op.Has("branches_out")) return;
  std::vector<int> out = BranchesOf(s->grid, op, "branches_out");
  std::sort(out.begin(), out.end());
  if (std::adjacent_find(out.begin(), out.end()) != out.end()) {
    op.Fail("branches_out", "a branch is listed twice");
  }
  if (!Connected(s->grid, {out, {}})) {
    op.Fail("branches_out", "the outage splits the grid into islands; expected it connected");
  }
  for (auto k = out.rbegin(); k != out.rend(); ++k) {
    s->branches_out.push_back(s->grid.branches[*k]);
    s->grid.branches.erase(s->grid.branches.begin() + *k);
  }
  std::reverse(s->branches_out.begin(), s->branches_out.end());
}

// delay_compensator: {max_relative_error: 0.15, seed: 3}: the DC baseline's delay estimates.
void ParseDelayCompensator(const YamlNode& n, Scenario* s) {
  n.ExpectOnly({"max_relative_error", "seed"});
  if (!s->has_channel || !s->channel.qos_file.empty()) {
    n.Fail("expected a channel with max_delay_s or delays_s to compensate");
  }
  const double e = n.NonNegativeNumber("max_relative_error", 0.0);
  if (e >= 1.0) n.Fail("max_relative_error", "expected a relative error in [0, 1)");
  const int seed = n.Integer("seed", static_cast<int>(s->seed));
  if (seed < 0) n.Fail("seed", "expected a non-negative integer");
  s->has_delay_compensator = true;
  s->delay_compensator = {e, static_cast<std::uint64_t>(seed)};
}

// Four finite numbers, one per state of an SG's PMU sample (delta rad, omega rad/s
// electrical, E' pu, Efd pu).
Eigen::Vector4d FourStates(const YamlNode& n, const std::string& key) {
  const std::vector<YamlNode> v = n.Sequence(key);
  if (v.size() != 4) n.Fail(key, "expected 4 numbers, one per state (delta, omega, E', Efd)");
  Eigen::Vector4d x;
  for (int k = 0; k < 4; ++k) x(k) = v[k].Number();
  if (!x.allFinite()) n.Fail(key, "expected finite numbers");
  return x;
}

// attacks: [{type: false_data, kind: bias|ramp|replay, ...} | {type: denial_of_service} |
//           {type: timestamp, offset_s}], each on one SG's stream over [start_s, end_s).
WamsAttack ParseAttack(const Scenario& s, const YamlNode& n) {
  const std::string type = n.String("type");
  WamsAttack a;
  a.generator = GeneratorOf(s.grid, n, "generator");
  const double start_s = n.NonNegativeNumber("start_s", 0.0);
  const double end_s = n.Number("end_s", s.horizon_s);
  if (end_s <= start_s) n.Fail("end_s", "expected end_s > start_s");
  a.first_step = std::lround(start_s / s.step_s);
  a.last_step = std::lround(end_s / s.step_s) - 1;
  const auto steps_of = [&](const std::string& key) {
    const long steps = std::lround(n.Number(key) / s.step_s);
    if (steps == 0) n.Fail(key, "expected at least one step (" + std::to_string(s.step_s) + " s)");
    return steps;
  };
  if (type == "false_data") {
    const std::string kind = n.String("kind");
    if (kind == "bias") {
      n.ExpectOnly({"type", "kind", "generator", "start_s", "end_s", "bias"});
      a.kind = WamsAttack::Kind::kBias;
      a.amount = FourStates(n, "bias");
    } else if (kind == "ramp") {
      n.ExpectOnly({"type", "kind", "generator", "start_s", "end_s", "rate_per_s"});
      a.kind = WamsAttack::Kind::kRamp;
      a.amount = s.step_s * FourStates(n, "rate_per_s");
    } else if (kind == "replay") {
      n.ExpectOnly({"type", "kind", "generator", "start_s", "end_s", "lag_s"});
      a.kind = WamsAttack::Kind::kReplay;
      a.steps = steps_of("lag_s");
      if (a.steps < 0) n.Fail("lag_s", "expected a lag > 0");
    } else {
      n.Fail("kind", "expected bias, ramp or replay, got '" + kind + "'");
    }
  } else if (type == "denial_of_service") {
    n.ExpectOnly({"type", "generator", "start_s", "end_s"});
    a.kind = WamsAttack::Kind::kDenial;
  } else if (type == "timestamp") {
    n.ExpectOnly({"type", "generator", "start_s", "end_s", "offset_s"});
    a.kind = WamsAttack::Kind::kTimestamp;
    a.steps = steps_of("offset_s");
  } else {
    n.Fail("type", "expected false_data, denial_of_service or timestamp, got '" + type + "'");
  }
  return a;
}

// sample_checks: {max_abs: [4], max_change_per_step: [4], wait_time_s}
void ParseSampleChecks(const YamlNode& n, double step_s, SampleChecks* c) {
  n.ExpectOnly({"max_abs", "max_change_per_step", "wait_time_s"});
  if (n.Has("wait_time_s")) {  // whole steps: a sample's age is counted in them
    const double steps = std::floor(n.NonNegativeNumber("wait_time_s", 0.0) / step_s + 1e-9);
    c->wait_steps = steps < 1e15 ? static_cast<long>(steps) : SampleChecks::kNoWait;
  }
  const auto bounds = [&n](const std::string& key, Eigen::Vector4d* out) {
    if (!n.Has(key)) return;  // no check of that kind
    *out = FourStates(n, key);
    if ((out->array() <= 0.0).any())
      n.Fail(key, "expected bounds > 0 (leave the field out for none)");
  };
  bounds("max_abs", &c->max_abs);
  bounds("max_change_per_step", &c->max_change_per_step);
}

// hosts: [{name, address, processes: [...]}]: names unique, addresses IPv4, each process
// named once.
std::vector<LaunchHost> ParseHosts(const YamlNode& n) {
  std::vector<LaunchHost> hosts;
  for (const YamlNode& h : n.Sequence("hosts")) {
    h.ExpectOnly({"name", "address", "processes"});
    LaunchHost host{h.String("name"), h.String("address"), {}};
    if (host.name.empty()) h.Fail("name", "expected a host name");
    for (const LaunchHost& other : hosts) {
      if (other.name == host.name) h.Fail("name", "'" + host.name + "' names two hosts");
    }
    in_addr parsed{};
    if (inet_pton(AF_INET, host.address.c_str(), &parsed) != 1) {
      h.Fail("address", "expected an IPv4 address such as 10.0.0.2, got '" + host.address + "'");
    }
    for (const YamlNode& p : h.Sequence("processes")) host.processes.push_back(p.String());
    if (host.processes.empty()) h.Fail("processes", "expected the processes this host runs");
    hosts.push_back(std::move(host));
  }
  return hosts;
}

// launch: {mode, lockstep, fail_safe, command_deadline_s, restart_timeout_s, startup_timeout_s,
//          domain, participant, topics, scheduling: {policy, priority}, processes: {area_agents,
//          vsc_agents}, hosts, record}
void ParseLaunch(const YamlNode& n, Scenario* s) {
  LaunchOptions& o = s->launch;
  n.ExpectOnly({"mode", "lockstep", "fail_safe", "command_deadline_s", "restart_timeout_s",
                "startup_timeout_s", "domain", "participant", "topics", "processes", "scheduling",
                "hosts", "record"});
  const std::string mode = n.String("mode", "lockstep");
  if (mode != "lockstep" && mode != "realtime") n.Fail("mode", "expected lockstep or realtime");
  o.mode =
      mode == "lockstep" ? LaunchOptions::TimeMode::kLockstep : LaunchOptions::TimeMode::kRealtime;
  const std::string lockstep = n.String("lockstep", "strict");
  if (lockstep != "strict" && lockstep != "deadline")
    n.Fail("lockstep", "expected strict or deadline");
  o.lockstep =
      lockstep == "strict" ? LaunchOptions::Lockstep::kStrict : LaunchOptions::Lockstep::kDeadline;
  const std::string fail_safe = n.String("fail_safe", "hold_last");
  if (fail_safe != "hold_last" && fail_safe != "zero") {
    n.Fail("fail_safe", "expected hold_last or zero");
  }
  o.fail_safe =
      fail_safe == "zero" ? LaunchOptions::FailSafe::kZero : LaunchOptions::FailSafe::kHoldLast;
  if (n.Has("command_deadline_s")) o.command_deadline_s = n.PositiveNumber("command_deadline_s");
  if (n.Has("restart_timeout_s")) o.restart_timeout_s = n.PositiveNumber("restart_timeout_s");
  if (n.Has("startup_timeout_s")) o.startup_timeout_s = n.PositiveNumber("startup_timeout_s");
  o.domain_id = n.Integer("domain", 0);
  if (o.domain_id < 0 || o.domain_id > 232)
    n.Fail("domain", "expected a DDS domain id in [0, 232]");
  if (n.Has("participant")) o.participant_file = PathBeside(s->file, n.String("participant"));
  if (n.Has("topics")) o.topics_file = PathBeside(s->file, n.String("topics"));
  if (n.Has("scheduling")) {
    const YamlNode sched = n["scheduling"];
    sched.ExpectOnly({"policy", "priority"});
    const std::string policy = sched.String("policy", "default");
    if (policy != "default" && policy != "fifo") sched.Fail("policy", "expected default or fifo");
    const int priority = sched.Integer("priority", 10);
    if (priority < 1 || priority > 99) sched.Fail("priority", "expected an integer in [1, 99]");
    o.fifo_priority = policy == "fifo" ? priority : 0;
  }
  if (n.Has("hosts")) o.hosts = ParseHosts(n);
  o.record = n.Bool("record", false);
  if (n.Has("processes")) {
    const YamlNode p = n["processes"];
    p.ExpectOnly({"area_agents", "vsc_agents"});
    const auto expect = [&p](const char* key, int needed, const char* what) {
      if (p.Has(key) && p.Integer(key) != needed) {
        p.Fail(key, "expected " + std::to_string(needed) + " (one per " + what +
                        " of the case), got " + std::to_string(p.Integer(key)));
      }
    };
    expect("area_agents", o.area_agents, "area");
    expect("vsc_agents", o.vsc_agents, "VSC");
  }
}

// train: {scenario, statistics_runs, iterations, workers}
void ParseTrain(const YamlNode& n, Scenario* s) {
  n.ExpectOnly({"scenario", "statistics_runs", "iterations", "workers"});
  LaunchTraining& t = s->train;
  s->has_train = true;
  t.scenario_file = PathBeside(s->file, n.String("scenario"));
  if (!std::filesystem::exists(t.scenario_file)) {
    n.Fail("scenario", "no such training scenario: " + t.scenario_file);
  }
  const auto positive = [&n](const char* key, long fallback) {
    const long v = n.Has(key) ? n.Integer(key) : fallback;
    if (v < 1) n.Fail(key, "expected a positive count, got " + std::to_string(v));
    return v;
  };
  t.statistics_runs = static_cast<int>(positive("statistics_runs", t.statistics_runs));
  t.iterations = n.Has("iterations") ? positive("iterations", 1) : 0;
  t.workers = static_cast<int>(positive("workers", t.workers));
  if (s->launch.mode != LaunchOptions::TimeMode::kLockstep) {
    n.Fail("scenario", "training rollouts run in lockstep; the launch's mode is realtime");
  }
}

// c37118: {address, voltage_base_kv, streams: [{port, format: float | int16, idcode}]}
void ParseC37118(const YamlNode& n, Scenario* s) {
  n.ExpectOnly({"address", "voltage_base_kv", "streams"});
  C37118Options& o = s->c37118;
  s->has_c37118 = true;
  o.address = n.String("address", o.address);
  if (n.Has("voltage_base_kv")) o.voltage_base_kv = n.PositiveNumber("voltage_base_kv");
  for (const YamlNode& m : n.Sequence("streams")) {
    m.ExpectOnly({"port", "format", "idcode"});
    C37118Stream& stream = o.streams.emplace_back();
    stream.port = m.Integer("port");
    if (stream.port < 1 || stream.port > 65535) m.Fail("port", "expected a TCP port in [1, 65535]");
    const std::string format = m.String("format", "float");
    if (format != "float" && format != "int16") m.Fail("format", "expected float or int16");
    stream.integer = format == "int16";
    stream.idcode = m.Integer("idcode", stream.idcode);
    if (stream.idcode < 1 || stream.idcode > 999)
      m.Fail("idcode", "expected an integer in [1, 999]");
  }
  if (o.streams.empty()) n.Fail("streams", "expected at least one stream");
}

}  // namespace

Scenario LoadScenario(const std::string& path) {
  const YamlNode root = YamlNode::LoadFile(path);
  root.ExpectOnly({"case", "plant", "horizon_s", "step_s", "seed", "gain", "channel",
                   "operating_point", "disturbances", "delay_compensator", "launch", "train",
                   "attacks", "sample_checks", "c37118"});
  Scenario s;
  s.file = path;
  s.case_file = PathBeside(path, root.String("case"));
  if (root.Has("plant")) {
    const YamlNode p = root["plant"];
    p.ExpectOnly({"model", "exciters"});
    const std::string model = p.String("model", "6th");
    if (model != "6th" && model != "4th" && model != "linear") {
      p.Fail("model", "expected 6th, 4th or linear");
    }
    s.model = model == "6th" ? ModelOrder::kSixth : ModelOrder::kFourth;
    s.linear_plant = model == "linear";
    const std::string exc = p.String("exciters", "paper");
    if (exc != "paper" && exc != "data") p.Fail("exciters", "expected paper or data");
    s.exciters = exc == "paper" ? ExciterChoice::kPaper : ExciterChoice::kData;
    if (s.model == ModelOrder::kFourth && s.exciters == ExciterChoice::kData) {
      p.Fail("exciters", "the 4th-order and linear models have the paper's exciter only");
    }
  }
  s.horizon_s = root.PositiveNumber("horizon_s");
  s.step_s = root.Has("step_s") ? root.PositiveNumber("step_s") : kControlStepS;
  if (s.step_s < 1e-4 || s.step_s > 1.0) root.Fail("step_s", "expected a step in [1e-4, 1] s");
  const double steps = s.horizon_s / s.step_s;
  constexpr double kMaxSteps = 1e7;  // every step is kept in memory (~1 kB each)
  if (steps > kMaxSteps) {
    root.Fail("horizon_s", "expected at most " + std::to_string(static_cast<long>(kMaxSteps)) +
                               " steps of step_s");
  }
  if (std::abs(steps - std::round(steps)) > 1e-9 * steps) {
    root.Fail("horizon_s",
              "expected a whole number of steps of " + std::to_string(s.step_s) + " s");
  }
  const int seed = root.Integer("seed", 1);
  if (seed < 0) root.Fail("seed", "expected a non-negative integer");
  s.seed = static_cast<std::uint64_t>(seed);
  try {
    s.grid = LoadCase(s.case_file);
  } catch (const InputError& e) {
    root["case"].Fail(e.what());
  }
  if (root.Has("operating_point")) ParseOperatingPoint(root["operating_point"], &s);
  const int ng = static_cast<int>(s.grid.generators.size());
  if (root.Has("gain")) {
    s.gain_file = PathBeside(path, root.String("gain"));
    try {
      s.gain = LoadGain(s.gain_file, ng, static_cast<int>(s.grid.vscs.size()));
    } catch (const InputError& e) {
      root["gain"].Fail(e.what());
    }
  } else {
    s.gain = Eigen::MatrixXd::Zero(0, kWadcStatesPerGenerator * ng);
  }
  if (root.Has("channel")) ParseChannel(root["channel"], &s);
  if (root.Has("delay_compensator")) ParseDelayCompensator(root["delay_compensator"], &s);
  s.launch.area_agents = static_cast<int>(s.grid.areas.size());
  s.launch.vsc_agents = static_cast<int>(s.grid.vscs.size());
  if (root.Has("launch")) ParseLaunch(root["launch"], &s);
  if (root.Has("train")) ParseTrain(root["train"], &s);
  if (root.Has("c37118")) ParseC37118(root["c37118"], &s);
  s.power_flow = SolvePowerFlow(s.grid);
  std::mt19937_64 rng(s.seed);
  if (root.Has("disturbances")) {
    for (const YamlNode& d : root.Sequence("disturbances")) {
      AddDisturbance(s, d, rng, &s.disturbances);
    }
  }
  if (root.Has("attacks")) {
    for (const YamlNode& a : root.Sequence("attacks")) s.attacks.push_back(ParseAttack(s, a));
  }
  if (root.Has("sample_checks"))
    ParseSampleChecks(root["sample_checks"], s.step_s, &s.sample_checks);
  return s;
}

ChannelModel ScenarioLinks(const Scenario& s) {
  if (!s.has_channel) return IdealChannel(static_cast<int>(s.grid.generators.size()));
  try {
    return DrawChannel(s.channel, s.step_s);
  } catch (const InputError& e) {
    throw InputError(s.file + ": channel.qos: " + e.what());
  }
}

ChannelModel ReceivingChannel(const Scenario& s, ChannelModel links) {
  links.attacks = s.attacks;
  links.checks = s.sample_checks;
  return links;
}

}  // namespace wadc
