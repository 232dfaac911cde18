// MATPOWER case files (version 2) as cases; the column meanings are MATPOWER's case format
// (its CASEFORMAT help): bus, gen and branch in MW, MVAr and per unit.
#include <fmt/format.h>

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

BusType MatpowerBusType(const MatlabData& data, const MatlabMatrix& m, int row) {
  switch (data.IntegerEntry(m, row, 1, "BUS_TYPE")) {
    case 1:
      return BusType::kPQ;
    case 2:
      return BusType::kPV;
    case 3:
      return BusType::kSlack;
    case 4:
      data.Fail(m, row, 1, "BUS_TYPE", "an isolated bus (4) is not imported: remove it");
    default:
      data.Fail(m, row, 1, "BUS_TYPE", "expected 1 (PQ), 2 (PV) or 3 (reference)");
  }
}

// bus: BUS_I, BUS_TYPE, PD, QD (MW, MVAr), GS, BS (at 1 pu), BUS_AREA, VM, VA (deg).
std::vector<Bus> MatpowerBuses(const MatlabData& data, double base_mva,
                               std::map<int, int>* bus_rows) {
  const MatlabMatrix& m = data.Matrix("mpc.bus");
  std::vector<Bus> buses;
  for (int r = 0; r < static_cast<int>(m.rows.size()); ++r) {
    Bus b;
    b.id = data.IntegerEntry(m, r, 0, "BUS_I");
    if (!bus_rows->emplace(b.id, r).second) {
      data.Fail(m, r, 0, "BUS_I", fmt::format("bus {} is given twice", b.id));
    }
    b.type = MatpowerBusType(data, m, r);
    b.p_load = data.Entry(m, r, 2, "PD") / base_mva;
    b.q_load = data.Entry(m, r, 3, "QD") / base_mva;
    b.g_shunt = data.Entry(m, r, 4, "GS") / base_mva;
    b.b_shunt = data.Entry(m, r, 5, "BS") / base_mva;
    b.area = data.IntegerEntry(m, r, 6, "BUS_AREA");
    b.vm = Positive(data, m, r, 7, "VM");
    b.va_deg = b.type == BusType::kSlack ? data.Entry(m, r, 8, "VA") : 0.0;
    buses.push_back(b);
  }
  return buses;
}

// gen: GEN_BUS, PG (MW), QG, QMAX, QMIN, VG, MBASE, GEN_STATUS. The in-service generators
// of a bus are one generator of the case (its machine data come from a PST file, by bus);
// a PV bus without one is a PQ bus, as in MATPOWER's power flow.
std::vector<Generator> MatpowerGenerators(const MatlabData& data, const std::map<int, int>& rows,
                                          std::vector<Bus>* buses,
                                          std::vector<std::string>* notes) {
  const MatlabMatrix& m = data.Matrix("mpc.gen");
  std::vector<Generator> generators;
  std::map<int, int> generator_of_bus;
  std::map<int, double> vg_of_bus;
  for (int r = 0; r < static_cast<int>(m.rows.size()); ++r) {
    if (data.Entry(m, r, 7, "GEN_STATUS") <= 0.0) continue;
    const int id = KnownBus(data, m, r, 0, "GEN_BUS", rows);
    Bus& b = (*buses)[rows.at(id)];
    if (b.type == BusType::kPQ) {
      data.Fail(m, r, 0, "GEN_BUS",
                fmt::format("expected a PV or reference bus; bus {} is PQ (type 1)", id));
    }
    const double vg = Positive(data, m, r, 5, "VG");
    const auto [at, first] = vg_of_bus.emplace(id, vg);
    if (!first && at->second != vg) {
      data.Fail(m, r, 5, "VG", fmt::format("expected the VG of bus {}'s other generator", id));
    }
    b.vm = vg;
    b.p_gen += data.Entry(m, r, 1, "PG") / data.Scalar("mpc.baseMVA");
    if (first) {
      generator_of_bus[id] = static_cast<int>(generators.size());
      Generator g;
      g.id = "G" + std::to_string(r + 1);
      g.bus = id;
      g.has_dynamics = false;
      generators.push_back(g);
    } else {
      notes->push_back(fmt::format("gen row {} at bus {} is part of generator {}.", r + 1, id,
                                   generators[generator_of_bus[id]].id));
    }
  }
  for (Bus& b : *buses) {
    if (b.type == BusType::kPQ || vg_of_bus.count(b.id)) continue;
    if (b.type == BusType::kSlack) {
      data.Fail(data.Matrix("mpc.bus"), rows.at(b.id), 1, "BUS_TYPE",
                "the reference bus has no in-service generator");
    }
    b.type = BusType::kPQ;
    notes->push_back(fmt::format("bus {}: PV without an in-service generator, so PQ.", b.id));
  }
  return generators;
}

// branch: F_BUS, T_BUS, BR_R, BR_X, BR_B (pu), RATE_A..C, TAP (0: a line), SHIFT (deg),
// BR_STATUS. Out-of-service branches are left out.
std::vector<Branch> MatpowerBranches(const MatlabData& data, const std::map<int, int>& rows) {
  const MatlabMatrix& m = data.Matrix("mpc.branch");
  std::vector<Branch> branches;
  for (int r = 0; r < static_cast<int>(m.rows.size()); ++r) {
    if (data.Entry(m, r, 10, "BR_STATUS") <= 0.0) continue;
    Branch br;
    br.from = KnownBus(data, m, r, 0, "F_BUS", rows);
    br.to = KnownBus(data, m, r, 1, "T_BUS", rows);
    if (br.from == br.to) data.Fail(m, r, 1, "T_BUS", "expected a bus other than F_BUS");
    br.r = NonNegative(data, m, r, 2, "BR_R");
    br.x = Positive(data, m, r, 3, "BR_X");
    br.b = NonNegative(data, m, r, 4, "BR_B");
    br.tap = NonNegative(data, m, r, 8, "TAP");
    if (br.tap == 0.0) br.tap = 1.0;
    br.shift_deg = data.Entry(m, r, 9, "SHIFT");
    branches.push_back(br);
  }
  import::NumberCircuits(&branches);
  return branches;
}

std::vector<Area> AreasOf(const std::vector<Bus>& buses) {
  std::set<int> ids;
  for (const Bus& b : buses) ids.insert(b.area);
  std::vector<Area> areas;
  for (int id : ids) areas.push_back({id, "area " + std::to_string(id)});
  return areas;
}

MatlabData LoadVersion2(const std::string& path) {
  MatlabData data = MatlabData::LoadFile(path);
  const std::string version = data.String("mpc.version");
  if (version != "2") {
    throw InputError(
        fmt::format("{}: mpc.version is '{}', expected '2' (MATPOWER case format "
                    "version 2)",
                    path, version));
  }
  return data;
}

}  // namespace

ImportedCase ImportMatpowerCase(const std::string& path) {
  const MatlabData data = LoadVersion2(path);
  ImportedCase out;
  Case& c = out.grid;
  c.source_file = path;
  const std::string file = import::FileName(path);
  c.name = file.substr(0, file.rfind('.'));
  c.base_mva = data.Scalar("mpc.baseMVA");
  if (!(c.base_mva > 0.0)) {
    throw InputError(fmt::format("{}: mpc.baseMVA: expected a positive number", path));
  }
  c.frequency_hz = 60.0;  // MATPOWER's power flow has no frequency; the dynamics need one
  std::map<int, int> rows;
  c.buses = MatpowerBuses(data, c.base_mva, &rows);
  c.generators = MatpowerGenerators(data, rows, &c.buses, &out.notes);
  c.branches = MatpowerBranches(data, rows);
  c.areas = AreasOf(c.buses);
  out.header = {fmt::format("Imported by `wadc import matpower` from the MATPOWER case {}", file),
                fmt::format("in its bus numbers; per unit on its {} MVA base; 60 Hz assumed "
                            "(MATPOWER gives none).",
                            c.base_mva)};
  return out;
}

RecordedVoltages MatpowerRecordedVoltages(const std::string& path) {
  const MatlabData data = LoadVersion2(path);
  const MatlabMatrix& m = data.Matrix("mpc.bus");
  RecordedVoltages v;
  for (int r = 0; r < static_cast<int>(m.rows.size()); ++r) {
    v.bus.push_back(data.IntegerEntry(m, r, 0, "BUS_I"));
    v.vm.push_back(data.Entry(m, r, 7, "VM"));
    v.va_deg.push_back(data.Entry(m, r, 8, "VA"));
  }
  return v;
}

}  // namespace wadc
