#include "core/io/case.hpp"

#include <map>
#include <numbers>
#include <set>

#include "core/error.hpp"
#include "core/io/yaml_node.hpp"

namespace wadc {

int Case::BusIndex(int bus_id) const {
  for (std::size_t i = 0; i < buses.size(); ++i) {
    if (buses[i].id == bus_id) return static_cast<int>(i);
  }
  return -1;
}

int Case::GeneratorIndex(const std::string& id) const {
  for (std::size_t i = 0; i < generators.size(); ++i) {
    if (generators[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

int Case::VscIndex(const std::string& id) const {
  for (std::size_t i = 0; i < vscs.size(); ++i) {
    if (vscs[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

int Case::BranchIndex(int from, int to, int circuit) const {
  for (std::size_t i = 0; i < branches.size(); ++i) {
    const Branch& br = branches[i];
    const bool ends = (br.from == from && br.to == to) || (br.from == to && br.to == from);
    if (ends && br.circuit == circuit) return static_cast<int>(i);
  }
  return -1;
}

bool Case::AreasCommunicate(int a, int b) const {
  if (a == b) return true;
  for (const auto& [p, q] : communication) {
    if ((p == a && q == b) || (p == b && q == a)) return true;
  }
  return false;
}

double Case::omega0() const { return 2.0 * std::numbers::pi * frequency_hz; }

namespace {

BusType ParseBusType(const YamlNode& n) {
  const std::string t = n.String("type");
  if (t == "slack") return BusType::kSlack;
  if (t == "pv") return BusType::kPV;
  if (t == "pq") return BusType::kPQ;
  n.Fail("type", "expected slack, pv or pq, got '" + t + "'");
}

Bus ParseBus(const YamlNode& n) {
  n.ExpectOnly(
      {"id", "area", "type", "vm", "va_deg", "p_gen", "p_load", "q_load", "g_shunt", "b_shunt"});
  Bus b;
  b.id = n.Integer("id");
  b.area = n.Integer("area");
  b.type = ParseBusType(n);
  b.vm = n.Number("vm", 1.0);
  if (!(b.vm > 0.0)) n.Fail("vm", "expected a positive voltage magnitude");
  b.va_deg = n.Number("va_deg", 0.0);
  b.p_gen = n.Number("p_gen", 0.0);
  b.p_load = n.Number("p_load", 0.0);
  b.q_load = n.Number("q_load", 0.0);
  b.g_shunt = n.Number("g_shunt", 0.0);
  b.b_shunt = n.Number("b_shunt", 0.0);
  return b;
}

Branch ParseBranch(const YamlNode& n) {
  n.ExpectOnly({"from", "to", "r", "x", "b", "tap", "shift_deg", "circuit"});
  Branch br;
  br.from = n.Integer("from");
  br.to = n.Integer("to");
  br.circuit = n.Integer("circuit", 1);
  br.r = n.NonNegativeNumber("r", 0.0);
  br.x = n.PositiveNumber("x");
  br.b = n.NonNegativeNumber("b", 0.0);
  br.tap = n.Number("tap", 1.0);
  if (!(br.tap > 0.0)) n.Fail("tap", "expected a positive off-nominal ratio");
  br.shift_deg = n.Number("shift_deg", 0.0);
  return br;
}

DataExciter ParseDataExciter(const YamlNode& n) {
  DataExciter e;
  const std::string type = n.String("type");
  if (type == "none") {
    n.ExpectOnly({"type"});
    return e;
  }
  if (type == "dc1") {
    n.ExpectOnly({"type", "tr_s", "ka", "ta_s", "vr_max", "vr_min", "ke", "te_s", "e1", "se1", "e2",
                  "se2", "kf", "tf_s"});
    e.type = DataExciter::Type::kDc1;
    e.tr_s = n.NonNegativeNumber("tr_s", 0.0);
    e.ka = n.PositiveNumber("ka");
    e.ta_s = n.PositiveNumber("ta_s");
    e.vr_max = n.Number("vr_max");
    e.vr_min = n.Number("vr_min");
    e.ke = n.Number("ke");
    e.te_s = n.PositiveNumber("te_s");
    e.e1 = n.PositiveNumber("e1");
    e.se1 = n.PositiveNumber("se1");
    e.e2 = n.PositiveNumber("e2");
    e.se2 = n.PositiveNumber("se2");
    e.kf = n.NonNegativeNumber("kf", 0.0);
    e.tf_s = n.PositiveNumber("tf_s");
    if (e.e2 <= e.e1) n.Fail("e2", "expected e2 > e1 (two saturation points)");
  } else if (type == "static") {
    n.ExpectOnly({"type", "tr_s", "ka", "vr_max", "vr_min"});
    e.type = DataExciter::Type::kStatic;
    e.tr_s = n.PositiveNumber("tr_s");
    e.ka = n.PositiveNumber("ka");
    e.vr_max = n.Number("vr_max");
    e.vr_min = n.Number("vr_min");
  } else {
    n.Fail("type", "expected none, dc1 or static, got '" + type + "'");
  }
  if (e.vr_max <= e.vr_min) n.Fail("vr_max", "expected vr_max > vr_min");
  return e;
}

// The keys of a machine's dynamic data: a generator with none of them is a power-flow
// generator only; with any of them, the required ones must all be there.
constexpr const char* kDynamicKeys[] = {"xl",        "ra",          "xd",           "xd_prime",
                                        "xd_second", "td0_prime_s", "td0_second_s", "xq",
                                        "xq_prime",  "xq_second",   "tq0_prime_s",  "tq0_second_s",
                                        "h_s",       "d_pu",        "exciter",      "data_exciter"};

Generator ParseGenerator(const YamlNode& n) {
  n.ExpectOnly({"id", "bus", "mva_base_data", "xl", "ra", "xd", "xd_prime", "xd_second",
                "td0_prime_s", "td0_second_s", "xq", "xq_prime", "xq_second", "tq0_prime_s",
                "tq0_second_s", "h_s", "d_pu", "exciter", "data_exciter"});
  Generator g;
  g.id = n.String("id");
  g.bus = n.Integer("bus");
  g.mva_base_data = n.Number("mva_base_data", 0.0);
  if (g.mva_base_data < 0.0) n.Fail("mva_base_data", "expected a positive machine base");
  // A machine given by its bus alone has no dynamic data (power flow only).
  g.has_dynamics = false;
  for (const char* key : kDynamicKeys) g.has_dynamics = g.has_dynamics || n.Has(key);
  if (!g.has_dynamics) return g;
  g.xl = n.NonNegativeNumber("xl", 0.0);
  g.ra = n.NonNegativeNumber("ra", 0.0);
  g.xd = n.PositiveNumber("xd");
  g.xd_prime = n.PositiveNumber("xd_prime");
  g.xd_second = n.PositiveNumber("xd_second");
  g.td0_prime_s = n.PositiveNumber("td0_prime_s");
  g.td0_second_s = n.PositiveNumber("td0_second_s");
  g.xq = n.PositiveNumber("xq");
  g.xq_prime = n.PositiveNumber("xq_prime");
  g.xq_second = n.PositiveNumber("xq_second");
  g.tq0_prime_s = n.PositiveNumber("tq0_prime_s");
  g.tq0_second_s = n.PositiveNumber("tq0_second_s");
  g.h_s = n.PositiveNumber("h_s");
  g.d_pu = n.NonNegativeNumber("d_pu", 0.0);
  if (!(g.xd > g.xd_prime && g.xd_prime > g.xd_second && g.xd_second > g.xl)) {
    n.Fail("xd", "expected xd > xd_prime > xd_second > xl");
  }
  if (!(g.xq >= g.xq_prime && g.xq_prime > g.xq_second && g.xq_second > g.xl)) {
    n.Fail("xq", "expected xq >= xq_prime > xq_second > xl");
  }
  if (n.Has("exciter")) {
    const YamlNode e = n["exciter"];
    e.ExpectOnly({"ka", "ta_s"});
    g.exciter.ka = e.PositiveNumber("ka");
    g.exciter.ta_s = e.PositiveNumber("ta_s");
  }
  if (n.Has("data_exciter")) g.data_exciter = ParseDataExciter(n["data_exciter"]);
  return g;
}

Vsc ParseVsc(const YamlNode& n) {
  n.ExpectOnly({"id", "bus", "p0", "q0", "rating", "low_voltage_pu"});
  Vsc v;
  v.id = n.String("id");
  v.bus = n.Integer("bus");
  v.p0 = n.Number("p0");
  v.q0 = n.Number("q0", 0.0);
  v.rating = n.PositiveNumber("rating");
  v.low_voltage_pu = n.Number("low_voltage_pu", 0.5);
  if (!(v.low_voltage_pu > 0.0 && v.low_voltage_pu < 1.0)) {
    n.Fail("low_voltage_pu", "expected a voltage in (0, 1) pu");
  }
  if (std::hypot(v.p0, v.q0) > v.rating) n.Fail("p0", "|p0 + j q0| exceeds the rating");
  return v;
}

// Cross-references: every id unique, every bus, area and graph edge names something.
void CheckReferences(const Case& c, const YamlNode& root) {
  std::set<int> area_ids;
  for (const auto& a : root.Sequence("areas")) {
    if (!area_ids.insert(a.Integer("id")).second) a.Fail("id", "duplicate area id");
  }
  const auto buses = root.Sequence("buses");
  std::set<int> bus_ids;
  int slack_count = 0;
  for (std::size_t i = 0; i < buses.size(); ++i) {
    if (!bus_ids.insert(c.buses[i].id).second) buses[i].Fail("id", "duplicate bus id");
    if (!area_ids.count(c.buses[i].area)) buses[i].Fail("area", "names no area in 'areas'");
    slack_count += c.buses[i].type == BusType::kSlack;
  }
  if (slack_count != 1) {
    root.Fail("buses", "expected exactly one slack bus, found " + std::to_string(slack_count));
  }
  const auto branches = root.Sequence("branches");
  std::set<std::tuple<int, int, int>> branch_keys;
  for (std::size_t i = 0; i < branches.size(); ++i) {
    const Branch& br = c.branches[i];
    if (!bus_ids.count(br.from)) branches[i].Fail("from", "unknown bus " + std::to_string(br.from));
    if (!bus_ids.count(br.to)) branches[i].Fail("to", "unknown bus " + std::to_string(br.to));
    if (br.from == br.to) branches[i].Fail("to", "a branch must join two different buses");
    const auto key =
        std::make_tuple(std::min(br.from, br.to), std::max(br.from, br.to), br.circuit);
    if (!branch_keys.insert(key).second) {
      branches[i].Fail("circuit", "duplicate branch (give parallel circuits distinct numbers)");
    }
  }
  const auto gens = root.Sequence("generators");
  std::set<std::string> ids;
  std::set<int> gen_buses;
  for (std::size_t i = 0; i < gens.size(); ++i) {
    const Generator& g = c.generators[i];
    if (!ids.insert(g.id).second) gens[i].Fail("id", "duplicate id '" + g.id + "'");
    const int b = c.BusIndex(g.bus);
    if (b < 0) gens[i].Fail("bus", "unknown bus " + std::to_string(g.bus));
    if (c.buses[b].type == BusType::kPQ) {
      gens[i].Fail("bus",
                   "generator on PQ bus " + std::to_string(g.bus) + " (expected pv or slack)");
    }
    if (!gen_buses.insert(g.bus).second) gens[i].Fail("bus", "two generators on one bus");
  }
  for (const Bus& b : c.buses) {
    if (b.type != BusType::kPQ && !gen_buses.count(b.id)) {
      root.Fail("buses", "bus " + std::to_string(b.id) + " is slack/pv but has no generator");
    }
  }
  const auto vscs = root.Has("vscs") ? root.Sequence("vscs") : std::vector<YamlNode>{};
  for (std::size_t i = 0; i < vscs.size(); ++i) {
    const Vsc& v = c.vscs[i];
    if (!ids.insert(v.id).second) vscs[i].Fail("id", "duplicate id '" + v.id + "'");
    const int b = c.BusIndex(v.bus);
    if (b < 0) vscs[i].Fail("bus", "unknown bus " + std::to_string(v.bus));
    if (c.buses[b].type != BusType::kPQ) vscs[i].Fail("bus", "a VSC must sit on a PQ bus");
  }
  const auto edges =
      root.Has("communication") ? root.Sequence("communication") : std::vector<YamlNode>{};
  for (const auto& e : edges) {
    const auto ends = e.Elements();
    if (ends.size() != 2) e.Fail("expected a pair of area ids [a, b]");
    for (const auto& end : ends) {
      if (!area_ids.count(end.Integer())) end.Fail("names no area in 'areas'");
    }
  }
}

}  // namespace

namespace {

Case CaseFrom(const YamlNode& root, const std::string& path) {
  root.ExpectOnly({"name", "base_mva", "frequency_hz", "areas", "communication", "buses",
                   "branches", "generators", "vscs"});
  Case c;
  c.source_file = path;
  c.name = root.String("name");
  c.base_mva = root.PositiveNumber("base_mva");
  c.frequency_hz = root.PositiveNumber("frequency_hz");
  for (const auto& a : root.Sequence("areas")) {
    a.ExpectOnly({"id", "name"});
    c.areas.push_back({a.Integer("id"), a.String("name", "")});
  }
  if (root.Has("communication")) {
    for (const auto& e : root.Sequence("communication")) {
      const auto ends = e.Elements();
      if (ends.size() != 2) e.Fail("expected a pair of area ids [a, b]");
      c.communication.emplace_back(ends[0].Integer(), ends[1].Integer());
    }
  }
  for (const auto& b : root.Sequence("buses")) c.buses.push_back(ParseBus(b));
  for (const auto& b : root.Sequence("branches")) c.branches.push_back(ParseBranch(b));
  for (const auto& g : root.Sequence("generators")) c.generators.push_back(ParseGenerator(g));
  if (root.Has("vscs")) {
    for (const auto& v : root.Sequence("vscs")) c.vscs.push_back(ParseVsc(v));
  }
  if (c.generators.empty()) root.Fail("generators", "expected at least one generator");
  CheckReferences(c, root);
  return c;
}

}  // namespace

Case LoadCase(const std::string& path) { return CaseFrom(YamlNode::LoadFile(path), path); }

Case ParseCase(const std::string& yaml_text, const std::string& name) {
  return CaseFrom(YamlNode::LoadText(yaml_text, name), name);
}

void RequireMachineDynamics(const Case& c) {
  std::string missing;
  for (const Generator& g : c.generators) {
    if (g.has_dynamics) continue;
    missing += (missing.empty() ? "" : ", ") + g.id + " (bus " + std::to_string(g.bus) + ")";
  }
  if (missing.empty()) return;
  throw InputError(c.source_file + ": generators " + missing +
                   " have no dynamic data (xd, xd_prime, xd_second, xq, ..., the time "
                   "constants and h_s): a dynamic model needs them; give them in the case or "
                   "import it with `wadc import matpower SOURCE.m --dynamics PST_FILE.m`");
}

}  // namespace wadc
