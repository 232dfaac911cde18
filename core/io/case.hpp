// The case file: network, loads, machines, VSCs, areas and the WAMS communication graph.
// Per unit on the system base; bus and generator numbering as the file gives them.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace wadc {

enum class BusType { kSlack, kPV, kPQ };

struct Bus {
  int id = 0;
  int area = 0;
  BusType type = BusType::kPQ;
  double vm = 1.0;      // set point (slack, PV) or start value (PQ)
  double va_deg = 0.0;  // slack angle
  double p_gen = 0.0;   // scheduled generation at PV buses
  double p_load = 0.0, q_load = 0.0;
  double g_shunt = 0.0, b_shunt = 0.0;
};

struct Branch {
  int from = 0, to = 0, circuit = 1;
  double r = 0.0, x = 0.0, b = 0.0;  // series impedance, total line charging
  double tap = 1.0;                  // off-nominal ratio on the `from` side
  double shift_deg = 0.0;
};

// The paper's first-order exciter, eq. (1d): T_a dE_fd/dt = -E_fd + K_a (V_ref + dV - V).
struct FirstOrderExciter {
  double ka = 20.0;
  double ta_s = 0.05;
};

// The exciters of the source data (PST exc_con): IEEE DC1 or a static exciter.
struct DataExciter {
  enum class Type { kNone, kDc1, kStatic } type = Type::kNone;
  double tr_s = 0.0, ka = 0.0, ta_s = 0.0, vr_max = 0.0, vr_min = 0.0;
  double ke = 0.0, te_s = 0.0, e1 = 0.0, se1 = 0.0, e2 = 0.0, se2 = 0.0, kf = 0.0, tf_s = 0.0;
};

struct Generator {
  std::string id;
  int bus = 0;
  // False for a machine given only by its bus (a MATPOWER import): the power flow runs, the
  // dynamic models refuse it (MachineModel names what is missing).
  bool has_dynamics = true;
  double mva_base_data = 0.0;  // the source data's machine base (0: not given)
  double xl = 0.0, ra = 0.0;
  double xd = 0.0, xd_prime = 0.0, xd_second = 0.0, td0_prime_s = 0.0, td0_second_s = 0.0;
  double xq = 0.0, xq_prime = 0.0, xq_second = 0.0, tq0_prime_s = 0.0, tq0_second_s = 0.0;
  double h_s = 0.0;   // inertia constant on the system base
  double d_pu = 0.0;  // damping, pu power per pu speed
  FirstOrderExciter exciter;
  DataExciter data_exciter;
};

struct Vsc {
  std::string id;
  int bus = 0;
  double p0 = 0.0, q0 = 0.0;  // power-flow injection
  double rating = 0.0;        // apparent-power rating
  // Below this terminal voltage the converter's current limit makes it a constant-current
  // source (S scales with |V|): a fault next to a VSC then stays solvable.
  double low_voltage_pu = 0.5;
};

struct Area {
  int id = 0;
  std::string name;
};

struct Case {
  std::string name;
  std::string source_file;
  double base_mva = 100.0;
  double frequency_hz = 60.0;
  std::vector<Area> areas;
  std::vector<std::pair<int, int>> communication;  // undirected area-to-area WAMS links
  std::vector<Bus> buses;
  std::vector<Branch> branches;
  std::vector<Generator> generators;
  std::vector<Vsc> vscs;

  int BusIndex(int bus_id) const;  // -1 when unknown
  int GeneratorIndex(const std::string& id) const;
  int VscIndex(const std::string& id) const;
  int BranchIndex(int from, int to, int circuit) const;  // either direction; -1 when unknown
  int AreaOfGenerator(int g) const { return buses[BusIndex(generators[g].bus)].area; }
  int AreaOfVsc(int v) const { return buses[BusIndex(vscs[v].bus)].area; }
  // True when the WAMS lets area a use measurements of area b (always for a == b).
  bool AreasCommunicate(int a, int b) const;
  double omega0() const;  // synchronous speed, rad/s
};

// Loads and validates a case file; every problem is an InputError naming file and field.
Case LoadCase(const std::string& path);
// The same from a case file's text, which the errors call `name`.
Case ParseCase(const std::string& yaml_text, const std::string& name);

// Throws an InputError naming the case file and every generator without dynamic data (and
// where to get them) unless all have them: what a dynamic model of the grid needs first.
void RequireMachineDynamics(const Case& c);

}  // namespace wadc
