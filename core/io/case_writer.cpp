#include "core/io/case_writer.hpp"

#include <fmt/format.h>

namespace wadc {

namespace {

std::string Num(double x) { return fmt::format("{}", x); }

// `, key: value` when the value differs from the field's default in the format.
void Optional(std::string* out, const char* key, double value, double fallback) {
  if (value != fallback) *out += fmt::format(", {}: {}", key, Num(value));
}

const char* TypeName(BusType t) {
  switch (t) {
    case BusType::kSlack:
      return "slack";
    case BusType::kPV:
      return "pv";
    case BusType::kPQ:
      return "pq";
  }
  return "pq";
}

std::string BusLine(const Bus& b) {
  std::string s = fmt::format("  - {{id: {}, area: {}, type: {}, vm: {}", b.id, b.area,
                              TypeName(b.type), Num(b.vm));
  Optional(&s, "va_deg", b.va_deg, 0.0);
  Optional(&s, "p_gen", b.p_gen, 0.0);
  Optional(&s, "p_load", b.p_load, 0.0);
  Optional(&s, "q_load", b.q_load, 0.0);
  Optional(&s, "g_shunt", b.g_shunt, 0.0);
  Optional(&s, "b_shunt", b.b_shunt, 0.0);
  return s + "}\n";
}

std::string BranchLine(const Branch& br) {
  std::string s = fmt::format("  - {{from: {}, to: {}, r: {}, x: {}, b: {}", br.from, br.to,
                              Num(br.r), Num(br.x), Num(br.b));
  Optional(&s, "tap", br.tap, 1.0);
  Optional(&s, "shift_deg", br.shift_deg, 0.0);
  if (br.circuit != 1) s += fmt::format(", circuit: {}", br.circuit);
  return s + "}\n";
}

std::string DataExciterLine(const DataExciter& e) {
  switch (e.type) {
    case DataExciter::Type::kNone:
      return "    data_exciter: {type: none}\n";
    case DataExciter::Type::kStatic:
      return fmt::format(
          "    data_exciter: {{type: static, tr_s: {}, ka: {}, vr_max: {}, "
          "vr_min: {}}}\n",
          Num(e.tr_s), Num(e.ka), Num(e.vr_max), Num(e.vr_min));
    case DataExciter::Type::kDc1:
      return fmt::format(
          "    data_exciter: {{type: dc1, tr_s: {}, ka: {}, ta_s: {}, vr_max: {}, vr_min: {}, "
          "ke: {}, te_s: {}, e1: {}, se1: {}, e2: {}, se2: {}, kf: {}, tf_s: {}}}\n",
          Num(e.tr_s), Num(e.ka), Num(e.ta_s), Num(e.vr_max), Num(e.vr_min), Num(e.ke), Num(e.te_s),
          Num(e.e1), Num(e.se1), Num(e.e2), Num(e.se2), Num(e.kf), Num(e.tf_s));
  }
  return "";
}

std::string GeneratorLines(const Generator& g) {
  if (!g.has_dynamics) return fmt::format("  - {{id: {}, bus: {}}}\n", g.id, g.bus);
  std::string s = fmt::format("  - id: {}\n    bus: {}\n", g.id, g.bus);
  if (g.mva_base_data > 0.0) s += fmt::format("    mva_base_data: {}\n", Num(g.mva_base_data));
  const std::pair<const char*, double> fields[] = {{"xl", g.xl},
                                                   {"ra", g.ra},
                                                   {"xd", g.xd},
                                                   {"xd_prime", g.xd_prime},
                                                   {"xd_second", g.xd_second},
                                                   {"td0_prime_s", g.td0_prime_s},
                                                   {"td0_second_s", g.td0_second_s},
                                                   {"xq", g.xq},
                                                   {"xq_prime", g.xq_prime},
                                                   {"xq_second", g.xq_second},
                                                   {"tq0_prime_s", g.tq0_prime_s},
                                                   {"tq0_second_s", g.tq0_second_s},
                                                   {"h_s", g.h_s},
                                                   {"d_pu", g.d_pu}};
  for (const auto& [key, value] : fields) s += fmt::format("    {}: {}\n", key, Num(value));
  s += fmt::format("    exciter: {{ka: {}, ta_s: {}}}\n", Num(g.exciter.ka), Num(g.exciter.ta_s));
  return s + DataExciterLine(g.data_exciter);
}

std::string Comments(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l.empty() ? "#\n" : "# " + l + "\n";
  return s;
}

}  // namespace

std::string CaseYaml(const Case& c, const std::vector<std::string>& header,
                     const std::vector<std::string>& notes) {
  std::string s = Comments(header) + (notes.empty() ? "" : "#\n" + Comments(notes));
  s += fmt::format("name: {}\nbase_mva: {}\nfrequency_hz: {}\n\nareas:\n", c.name, Num(c.base_mva),
                   Num(c.frequency_hz));
  for (const Area& a : c.areas) s += fmt::format("  - {{id: {}, name: \"{}\"}}\n", a.id, a.name);
  if (!c.communication.empty()) {
    s += "\ncommunication:\n";
    for (const auto& [a, b] : c.communication) s += fmt::format("  - [{}, {}]\n", a, b);
  }
  s += "\nbuses:\n";
  for (const Bus& b : c.buses) s += BusLine(b);
  s += "\nbranches:\n";
  for (const Branch& br : c.branches) s += BranchLine(br);
  s += "\ngenerators:\n";
  for (const Generator& g : c.generators) s += GeneratorLines(g);
  if (!c.vscs.empty()) {
    s += "\nvscs:\n";
    for (const Vsc& v : c.vscs) {
      s += fmt::format("  - {{id: {}, bus: {}, p0: {}, q0: {}, rating: {}, low_voltage_pu: {}}}\n",
                       v.id, v.bus, Num(v.p0), Num(v.q0), Num(v.rating), Num(v.low_voltage_pu));
    }
  }
  return s;
}

}  // namespace wadc
