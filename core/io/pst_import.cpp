// PST data files (bus, line, mac_con, exc_con) as cases; the column meanings are PST's
// (the comments of its data files).
#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/error.hpp"
#include "core/io/case_import.hpp"
#include "core/io/import_support.hpp"

namespace wadc {

namespace {

using import::KnownBus;
using import::NonNegative;
using import::Positive;

// What PST's loadflow and simulation assume where the file does not set them.
constexpr double kPstBaseMva = 100.0;
constexpr double kPstFrequencyHz = 60.0;
// The matrices and numbers the import reads; the others are named in the case's notes.
const std::set<std::string> kImported = {"bus", "line", "mac_con", "exc_con", "basmva", "sys_freq"};

BusType PstBusType(const MatlabData& data, const MatlabMatrix& m, int row) {
  switch (data.IntegerEntry(m, row, 9, "bus type")) {
    case 1:
      return BusType::kSlack;
    case 2:
      return BusType::kPV;
    case 3:
      return BusType::kPQ;
    default:
      data.Fail(m, row, 9, "bus type", "expected 1 (swing), 2 (generator) or 3 (load)");
  }
}

// `bus`: number, V, angle (deg), p_gen, q_gen, p_load, q_load, G, B (pu), type.
std::vector<Bus> PstBuses(const MatlabData& data, std::map<int, int>* bus_rows) {
  const MatlabMatrix& m = data.Matrix("bus");
  std::vector<Bus> buses;
  for (int r = 0; r < static_cast<int>(m.rows.size()); ++r) {
    Bus b;
    b.id = data.IntegerEntry(m, r, 0, "bus number");
    if (!bus_rows->emplace(b.id, r).second) {
      data.Fail(m, r, 0, "bus number", fmt::format("bus {} is given twice", b.id));
    }
    b.area = 1;
    b.type = PstBusType(data, m, r);
    b.vm = Positive(data, m, r, 1, "voltage magnitude");
    b.va_deg = b.type == BusType::kSlack ? data.Entry(m, r, 2, "voltage angle") : 0.0;
    b.p_gen = data.Entry(m, r, 3, "p_gen");
    b.p_load = data.Entry(m, r, 5, "p_load");
    b.q_load = data.Entry(m, r, 6, "q_load");
    b.g_shunt = data.Entry(m, r, 7, "G shunt");
    b.b_shunt = data.Entry(m, r, 8, "B shunt");
    if (b.type == BusType::kPQ) {
      // PST's loadflow injects the generation a load bus gives (Kundur's two-area
      // capacitors are q_gen there): the case has it as negative load.
      b.p_load -= b.p_gen;
      b.q_load -= data.Entry(m, r, 4, "q_gen");
      b.p_gen = 0.0;
    }
    buses.push_back(b);
  }
  return buses;
}

// `line`: from, to, r, x, total charging b, tap (0 for none), phase shift (deg).
std::vector<Branch> PstBranches(const MatlabData& data, const std::map<int, int>& bus_rows) {
  const MatlabMatrix& m = data.Matrix("line");
  std::vector<Branch> branches;
  for (int r = 0; r < static_cast<int>(m.rows.size()); ++r) {
    Branch br;
    br.from = KnownBus(data, m, r, 0, "from bus", bus_rows);
    br.to = KnownBus(data, m, r, 1, "to bus", bus_rows);
    if (br.from == br.to) data.Fail(m, r, 1, "to bus", "expected a bus other than 'from'");
    br.r = NonNegative(data, m, r, 2, "resistance");
    br.x = Positive(data, m, r, 3, "reactance");
    br.b = NonNegative(data, m, r, 4, "line charging");
    br.tap = NonNegative(data, m, r, 5, "tap ratio");
    if (br.tap == 0.0) br.tap = 1.0;  // PST: no transformer
    br.shift_deg = m.columns() > 6 ? data.Entry(m, r, 6, "phase shift") : 0.0;
    branches.push_back(br);
  }
  import::NumberCircuits(&branches);
  return branches;
}

// mac_con columns (from 0) of the subtransient model the case format holds, with the
// per-unit fields converted from the machine base (column 2) to the system base.
struct MacColumn {
  int column;
  const char* field;
  double Generator::*member;
  enum class Unit { kImpedance, kSeconds } unit;
};
constexpr MacColumn kMacColumns[] = {
    {3, "x_l", &Generator::xl, MacColumn::Unit::kImpedance},
    {4, "r_a", &Generator::ra, MacColumn::Unit::kImpedance},
    {5, "x_d", &Generator::xd, MacColumn::Unit::kImpedance},
    {6, "x'_d", &Generator::xd_prime, MacColumn::Unit::kImpedance},
    {7, "x\"_d", &Generator::xd_second, MacColumn::Unit::kImpedance},
    {8, "T'_do", &Generator::td0_prime_s, MacColumn::Unit::kSeconds},
    {9, "T\"_do", &Generator::td0_second_s, MacColumn::Unit::kSeconds},
    {10, "x_q", &Generator::xq, MacColumn::Unit::kImpedance},
    {11, "x'_q", &Generator::xq_prime, MacColumn::Unit::kImpedance},
    {12, "x\"_q", &Generator::xq_second, MacColumn::Unit::kImpedance},
    {13, "T'_qo", &Generator::tq0_prime_s, MacColumn::Unit::kSeconds},
    {14, "T\"_qo", &Generator::tq0_second_s, MacColumn::Unit::kSeconds},
};
// Zero in these columns marks a machine model the case format lacks (classical or two-axis).
constexpr int kSubtransientColumns[] = {5, 7, 9, 12, 14};

void SetMachineDynamics(const MatlabData& data, const MatlabMatrix& m, int r, double base_mva,
                        Generator* g) {
  for (int column : kSubtransientColumns) {
    if (data.Entry(m, r, column, kMacColumns[column - 3].field) == 0.0) {
      data.Fail(m, r, column, kMacColumns[column - 3].field,
                "expected the subtransient model's data (the case format holds that model; "
                "classical and two-axis machines are not imported)");
    }
  }
  g->mva_base_data = Positive(data, m, r, 2, "machine base MVA");
  const double to_system = base_mva / g->mva_base_data;
  for (const MacColumn& c : kMacColumns) {
    const double v = NonNegative(data, m, r, c.column, c.field);
    g->*c.member = c.unit == MacColumn::Unit::kImpedance ? v * to_system : v;
  }
  g->h_s = Positive(data, m, r, 15, "H") / to_system;
  g->d_pu = NonNegative(data, m, r, 16, "d_0") / to_system;
  if (m.columns() > 17 && data.Entry(m, r, 17, "d_1") != 0.0) {
    data.Fail(m, r, 17, "d_1", "expected 0 (the case format has the damping d_0 only)");
  }
  g->has_dynamics = true;
}

// exc_con columns: type, machine, T_R, K_A, T_A, T_B, T_C, V_Rmax, V_Rmin, K_E, T_E, E_1,
// S_E(E_1), E_2, S_E(E_2), K_F, T_F. Type 1 is IEEE DC1; type 0 PST's simple exciter,
// static where T_A = 0 and without lead-lag.
DataExciter PstExciter(const MatlabData& data, const MatlabMatrix& m, int r) {
  DataExciter e;
  const int type = data.IntegerEntry(m, r, 0, "exciter type");
  if (type != 0 && type != 1) {
    data.Fail(
        m, r, 0, "exciter type",
        fmt::format("expected 0 (simple) or 1 (DC1); type {} is not in the case format", type));
  }
  const double tb = data.Entry(m, r, 5, "T_B"), tc = data.Entry(m, r, 6, "T_C");
  if (tb != 0.0 && tb != tc) {
    data.Fail(m, r, 5, "T_B", "expected 0 or T_B = T_C (the case format has no lead-lag)");
  }
  e.tr_s = NonNegative(data, m, r, 2, "T_R");
  e.ka = Positive(data, m, r, 3, "K_A");
  e.vr_max = data.Entry(m, r, 7, "V_Rmax");
  e.vr_min = data.Entry(m, r, 8, "V_Rmin");
  if (type == 0) {
    if (data.Entry(m, r, 4, "T_A") != 0.0) {
      data.Fail(m, r, 4, "T_A", "expected 0 for a simple exciter (the case's static one)");
    }
    e.type = DataExciter::Type::kStatic;
    return e;
  }
  e.type = DataExciter::Type::kDc1;
  e.ta_s = Positive(data, m, r, 4, "T_A");
  e.ke = data.Entry(m, r, 9, "K_E");
  e.te_s = Positive(data, m, r, 10, "T_E");
  e.e1 = Positive(data, m, r, 11, "E_1");
  e.se1 = Positive(data, m, r, 12, "S_E(E_1)");
  e.e2 = Positive(data, m, r, 13, "E_2");
  e.se2 = Positive(data, m, r, 14, "S_E(E_2)");
  e.kf = NonNegative(data, m, r, 15, "K_F");
  e.tf_s = Positive(data, m, r, 16, "T_F");
  return e;
}

// The exc_con row of each machine number (none when the file has no exc_con).
std::map<int, int> ExciterRows(const MatlabData& data, const std::set<int>& machines) {
  std::map<int, int> rows;
  if (!data.HasMatrix("exc_con")) return rows;
  const MatlabMatrix& m = data.Matrix("exc_con");
  for (int r = 0; r < static_cast<int>(m.rows.size()); ++r) {
    const int machine = data.IntegerEntry(m, r, 1, "machine number");
    if (!machines.count(machine)) {
      data.Fail(m, r, 1, "machine number", "expected a machine number of mac_con");
    }
    if (!rows.emplace(machine, r).second) {
      data.Fail(m, r, 1, "machine number", "a second exciter for this machine");
    }
  }
  return rows;
}

double OptionalScalar(const MatlabData& data, const std::string& name, double fallback) {
  return data.HasMatrix(name) ? data.Scalar(name) : fallback;
}

// The machine of each mac_con row: its number and its generator with dynamics and exciter.
std::vector<std::pair<int, Generator>> PstMachines(const MatlabData& data, double base_mva,
                                                   const std::map<int, int>& bus_rows) {
  const MatlabMatrix& mac = data.Matrix("mac_con");
  std::vector<std::pair<int, Generator>> machines;
  std::set<int> numbers;
  for (int r = 0; r < static_cast<int>(mac.rows.size()); ++r) {
    const int number = data.IntegerEntry(mac, r, 0, "machine number");
    if (!numbers.insert(number).second) {
      data.Fail(mac, r, 0, "machine number", "machine numbers must be distinct");
    }
    Generator g;
    g.id = "G" + std::to_string(number);
    g.bus = KnownBus(data, mac, r, 1, "bus number", bus_rows);
    SetMachineDynamics(data, mac, r, base_mva, &g);
    machines.emplace_back(number, g);
  }
  const std::map<int, int> exciter_rows = ExciterRows(data, numbers);
  for (auto& [number, g] : machines) {
    const auto it = exciter_rows.find(number);
    if (it != exciter_rows.end())
      g.data_exciter = PstExciter(data, data.Matrix("exc_con"), it->second);
  }
  return machines;
}

// PST lets a generator bus hold its voltage without a machine; the case needs one there.
void RequireMachineAtGeneratorBuses(const MatlabData& data, const Case& c) {
  std::set<int> machine_buses;
  for (const Generator& g : c.generators) machine_buses.insert(g.bus);
  for (int r = 0; r < static_cast<int>(c.buses.size()); ++r) {
    if (c.buses[r].type != BusType::kPQ && !machine_buses.count(c.buses[r].id)) {
      data.Fail(data.Matrix("bus"), r, 9, "bus type",
                "a swing or generator bus without a mac_con machine (the case format needs one "
                "there)");
    }
  }
}

std::vector<std::string> UnimportedNotes(const MatlabData& data) {
  std::string names;
  for (const auto& n : data.names()) {
    if (!kImported.count(n)) names += (names.empty() ? "" : ", ") + n;
  }
  std::vector<std::string> notes = {
      "mac_con: subtransient machines converted from the machine base (mva_base_data) to",
      "the system base; exciter: the paper's first-order exciter (eq. 1d, not in the data);",
      "data_exciter: exc_con (none where the data give none); a load bus's p_gen, q_gen are",
      "in its p_load, q_load with the opposite sign."};
  if (!names.empty()) notes.push_back("Not imported (outside the case format): " + names + ".");
  const MatlabMatrix& mac = data.Matrix("mac_con");
  std::string saturated;
  for (int r = 0; r < static_cast<int>(mac.rows.size()); ++r) {
    const bool given = mac.columns() > 20 && (mac.rows[r][19] != 0.0 || mac.rows[r][20] != 0.0);
    if (given) saturated += fmt::format(" G{}", data.IntegerEntry(mac, r, 0, "machine number"));
  }
  if (!saturated.empty()) {
    notes.push_back(
        "mac_con saturation S(1.0), S(1.2) not modelled (the case's machines have "
        "none):" +
        saturated + ".");
  }
  return notes;
}

}  // namespace

ImportedCase ImportPstCase(const std::string& path) {
  const MatlabData data = MatlabData::LoadFile(path);
  ImportedCase out;
  Case& c = out.grid;
  c.source_file = path;
  const std::string file = import::FileName(path);
  c.name = file.substr(0, file.rfind('.'));
  c.base_mva = OptionalScalar(data, "basmva", kPstBaseMva);
  c.frequency_hz = OptionalScalar(data, "sys_freq", kPstFrequencyHz);
  c.areas = {{1, "whole system (the source gives no areas)"}};
  std::map<int, int> bus_rows;
  c.buses = PstBuses(data, &bus_rows);
  c.branches = PstBranches(data, bus_rows);
  for (auto& [number, g] : PstMachines(data, c.base_mva, bus_rows)) c.generators.push_back(g);
  RequireMachineAtGeneratorBuses(data, c);
  out.header = {fmt::format("Imported by `wadc import pst` from the PST data file {}", file),
                fmt::format("in its bus numbers; per unit on the {} MVA system base, {} Hz.",
                            c.base_mva, c.frequency_hz)};
  out.notes = UnimportedNotes(data);
  return out;
}

void AddPstDynamics(const std::string& pst_path, ImportedCase* imported) {
  const MatlabData data = MatlabData::LoadFile(pst_path);
  Case& c = imported->grid;
  std::map<int, int> any_bus;  // the PST file's machines may sit at any bus of the case
  for (int i = 0; i < static_cast<int>(c.buses.size()); ++i) any_bus[c.buses[i].id] = i;
  std::map<int, Generator> machine_at_bus;
  for (auto& [number, g] : PstMachines(data, c.base_mva, any_bus)) machine_at_bus[g.bus] = g;
  for (Generator& g : c.generators) {
    if (g.has_dynamics) continue;
    const auto it = machine_at_bus.find(g.bus);
    if (it == machine_at_bus.end()) {
      throw InputError(fmt::format("{}: mac_con has no machine at bus {}, where {} of {} sits",
                                   pst_path, g.bus, g.id, c.source_file));
    }
    const std::string id = g.id;
    g = it->second;
    g.id = id;
  }
  imported->header.push_back(
      fmt::format("Machines and exciters from the PST data file {}.", import::FileName(pst_path)));
  const std::vector<std::string> notes = UnimportedNotes(data);
  imported->notes.insert(imported->notes.end(), notes.begin(), notes.end());
}

}  // namespace wadc
