// wadc powerflow | linearize | modes | lqr | cost: the operating point, the small-signal model,
// its DARE gain and the expected cost of a gain on it.
#include <fmt/format.h>

#include <algorithm>
#include <complex>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <numeric>
#include <optional>

#include "cli/commands.hpp"
#include "core/analysis/gain_cost.hpp"
#include "core/analysis/linear_model.hpp"
#include "core/analysis/modal_measures.hpp"
#include "core/analysis/power_flow.hpp"
#include "core/analysis/riccati.hpp"
#include "core/analysis/small_signal.hpp"
#include "core/control/structured_gain.hpp"
#include "core/control_step.hpp"
#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/case.hpp"
#include "core/io/matrix_io.hpp"
#include "core/models/grid_ode.hpp"

namespace wadc::cli {
namespace {

using nlohmann::json;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

json UnitConventions() {
  return {{"delta", "rad"},
          {"omega", "rad/s electrical speed deviation, d(delta)/dt = omega"},
          {"E", "pu"},
          {"Efd", "pu"},
          {"dV", "pu exciter reference"},
          {"dP", "pu active power on the system base"},
          {"time", "s"}};
}

void RunPowerFlow(const std::string& case_path, bool as_json) {
  const Case c = LoadCase(case_path);
  const PowerFlowResult pf = SolvePowerFlow(c);
  if (as_json) {
    json buses = json::array();
    for (int i = 0; i < static_cast<int>(c.buses.size()); ++i) {
      buses.push_back({{"bus", c.buses[i].id},
                       {"vm", pf.vm(i)},
                       {"va_deg", pf.va_rad(i) * kRadToDeg},
                       {"p_gen", pf.p_gen(i)},
                       {"q_gen", pf.q_gen(i)},
                       {"p_load", pf.p_load(i)},
                       {"q_load", pf.q_load(i)},
                       {"p_vsc", pf.p_vsc(i)},
                       {"q_vsc", pf.q_vsc(i)}});
    }
    std::cout << json{{"converged", true},
                      {"iterations", pf.iterations},
                      {"max_mismatch", pf.max_mismatch_pu},
                      {"base_mva", c.base_mva},
                      {"buses", buses}}
                     .dump(2)
              << '\n';
    return;
  }
  fmt::print("{}: converged in {} iterations, max mismatch {:.2e} pu (base {} MVA)\n", c.name,
             pf.iterations, pf.max_mismatch_pu, c.base_mva);
  fmt::print("{:>5} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>7}\n", "bus", "vm", "va_deg", "p_gen",
             "q_gen", "p_load", "q_load", "p_vsc");
  for (int i = 0; i < static_cast<int>(c.buses.size()); ++i) {
    fmt::print("{:>5} {:>8.4f} {:>9.3f} {:>9.4f} {:>9.4f} {:>9.4f} {:>9.4f} {:>7.3f}\n",
               c.buses[i].id, pf.vm(i), pf.va_rad(i) * kRadToDeg, pf.p_gen(i), pf.q_gen(i),
               pf.p_load(i), pf.q_load(i), pf.p_vsc(i));
  }
}

ModelOrder ParseOrder(const std::string& s) {
  return s == "6th" ? ModelOrder::kSixth : ModelOrder::kFourth;
}

ExciterChoice ParseExciters(const std::string& s) {
  return s == "data" ? ExciterChoice::kData : ExciterChoice::kPaper;
}

LinearizedCase Linearize(const std::string& case_path, ModelOrder order,
                         ExciterChoice exciters = ExciterChoice::kPaper) {
  return LinearizeCase(LoadCase(case_path), order, exciters, kControlStepS);
}

void RunLinearize(const std::string& case_path, const std::string& out_dir) {
  const LinearizedCase s = Linearize(case_path, ModelOrder::kFourth);
  std::filesystem::create_directories(out_dir);
  const auto path = [&](const char* name) {
    return (std::filesystem::path(out_dir) / name).string();
  };
  WriteMatrixCsv(path("A.csv"), s.linear.a);
  WriteMatrixCsv(path("B.csv"), s.linear.b);
  WriteMatrixCsv(path("Ac.csv"), s.linear.ac);
  WriteMatrixCsv(path("Bc.csv"), s.linear.bc);
  const Eigen::VectorXd& x0 = s.model->equilibrium();
  json op = json::object();
  for (int k = 0; k < x0.size(); ++k) op[s.linear.state_names[k]] = x0(k);
  json meta = {{"case", case_path},
               {"model", "4th-order flux-decay SG with first-order exciter (paper eq. 1)"},
               {"dt_s", s.linear.dt_s},
               {"discretization", "zero-order hold"},
               {"states", s.linear.state_names},
               {"inputs", s.linear.input_names},
               {"units", UnitConventions()},
               {"files", {{"A", "A.csv"}, {"B", "B.csv"}, {"Ac", "Ac.csv"}, {"Bc", "Bc.csv"}}},
               {"operating_point", op},
               {"voltage_reference", std::vector<double>(s.model->voltage_reference().begin(),
                                                         s.model->voltage_reference().end())},
               {"mechanical_power", std::vector<double>(s.model->mechanical_power().begin(),
                                                        s.model->mechanical_power().end())}};
  WriteFileAtomically(path("model.json"), meta.dump(2) + "\n");
  fmt::print("wrote A, B (dt = {} s), Ac, Bc ({} states, {} inputs) and model.json to {}\n",
             s.linear.dt_s, s.linear.a.rows(), s.linear.b.cols(), out_dir);
}

std::string GroupNames(const Case& c, const std::vector<int>& group) {
  std::string out;
  for (int g : group) out += (out.empty() ? "" : " ") + c.generators[g].id;
  return out.empty() ? "-" : out;
}

std::string GroupAreas(const Case& c, const std::vector<int>& group) {
  std::set<int> areas;
  for (int g : group) areas.insert(c.AreaOfGenerator(g));
  std::string out;
  for (int a : areas) out += (out.empty() ? "" : ",") + std::to_string(a);
  return out.empty() ? "-" : out;
}

json ModeJson(const Case& c, const Mode& m) {
  json part = json::object();
  for (int g = 0; g < m.generator_participation.size(); ++g) {
    part[c.generators[g].id] = m.generator_participation(g);
  }
  json a = json::array(), b = json::array();
  for (int g : m.group_a) a.push_back(c.generators[g].id);
  for (int g : m.group_b) b.push_back(c.generators[g].id);
  return {{"real", m.eigenvalue.real()},
          {"imag", m.eigenvalue.imag()},
          {"freq_hz", m.freq_hz},
          {"damping", m.damping},
          {"participation", part},
          {"swings", a},
          {"against", b}};
}

// Each kind of state's share of a mode ("G3.omega" is an omega) and, with `b`, each input's
// modal controllability |w' b_j|.
json ShapeJson(const LinearModel& lin, const ModeShape& shape, const Eigen::MatrixXd* b) {
  json kinds = json::object();
  for (int i = 0; i < shape.state_participation.size(); ++i) {
    const std::string& name = lin.state_names[i];
    const std::string kind = name.substr(name.rfind('.') + 1);
    kinds[kind] = kinds.value(kind, 0.0) + shape.state_participation(i);
  }
  json out = {{"state_kind_participation", kinds}};
  if (b != nullptr) {
    const Eigen::VectorXd c = ModalControllability(shape, *b);
    json per_input = json::object();
    for (int j = 0; j < c.size(); ++j) per_input[lin.input_names[j]] = c(j);
    out["controllability"] = per_input;
  }
  return out;
}

void PrintModes(const Case& c, const std::vector<Mode>& modes, const std::string& title) {
  fmt::print("{}\n{:>22} {:>9} {:>8}  {:<34} {}\n", title, "eigenvalue", "freq_Hz", "damping",
             "generators swinging ... (areas)", "... against (areas)");
  for (const Mode& m : modes) {
    fmt::print("{:>9.4f} {:+10.4f}j {:>9.4f} {:>8.4f}  {:<34} {}\n", m.eigenvalue.real(),
               m.eigenvalue.imag(), m.freq_hz, m.damping,
               GroupNames(c, m.group_a) + " (" + GroupAreas(c, m.group_a) + ")",
               GroupNames(c, m.group_b) + " (" + GroupAreas(c, m.group_b) + ")");
  }
}

void RunModes(const std::string& case_path, const std::string& gain_path,
              const std::string& order_name, const std::string& exciters, bool as_json, bool all) {
  const LinearizedCase s = Linearize(case_path, ParseOrder(order_name), ParseExciters(exciters));
  Eigen::MatrixXd a_c = s.linear.ac, a_d = s.linear.a;
  if (!gain_path.empty()) {
    const int ng = s.model->num_generators();
    const ClosedLoop closed =
        CloseLoop(s.linear, LoadGain(gain_path, ng, static_cast<int>(s.grid.vscs.size())),
                  WadcStateMap(*s.model));
    a_c = closed.ac;
    a_d = closed.a;
  }
  const std::vector<Mode> modes = AnalyzeModes(a_c, *s.model);
  if (as_json) {
    json list = json::array();
    for (const Mode& m : modes) {
      list.push_back(ModeJson(s.grid, m));
      list.back().update(ShapeJson(s.linear, ShapeOfMode(a_c, m.eigenvalue), &s.linear.bc));
    }
    json out = {{"case", case_path},
                {"model", order_name},
                {"exciters", exciters},
                {"units", UnitConventions()},
                {"closed_loop", !gain_path.empty()},
                {"modes", list}};
    if (!gain_path.empty()) {
      json discrete = json::array();
      for (const Mode& m : AnalyzeDiscreteModes(a_d, s.linear.dt_s, *s.model)) {
        discrete.push_back(ModeJson(s.grid, m));
        const std::complex<double> z = std::exp(m.eigenvalue * s.linear.dt_s);
        discrete.back().update(ShapeJson(s.linear, ShapeOfMode(a_d, z), nullptr));
      }
      out["discrete_modes"] = discrete;
      out["gain"] = gain_path;
    }
    std::cout << out.dump(2) << '\n';
    return;
  }
  const std::string loop = gain_path.empty() ? "open loop" : "closed loop A_c - B_c K";
  PrintModes(
      s.grid, all ? modes : ModesInBand(modes, 0.1, 2.0),
      fmt::format("{} model, {}, {}:", order_name, loop, all ? "every mode" : "modes in 0.1-2 Hz"));
  if (!gain_path.empty()) {
    PrintModes(s.grid, ModesInBand(AnalyzeDiscreteModes(a_d, s.linear.dt_s, *s.model), 0.1, 2.0),
               "discrete A - B K, equivalent continuous eigenvalues log(z)/dt:");
  }
}

void RunLqr(const std::string& case_path, const std::string& out_path,
            const std::vector<double>& q_weights, double r_weight,
            std::optional<double> r_vsc_weight, bool sg_only, bool structured) {
  const LinearizedCase s = Linearize(case_path, ModelOrder::kFourth);
  const int ng = s.model->num_generators();
  const Eigen::MatrixXd k = ReferenceLqrGain(s.grid, s.linear.a, s.linear.b,
                                             Eigen::Map<const Eigen::Vector4d>(q_weights.data()),
                                             r_weight, !sg_only, structured, r_vsc_weight);
  const int m = static_cast<int>(k.rows());
  const std::filesystem::path out(out_path);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  WriteMatrixCsv(out.string(), k);
  const std::vector<std::string> inputs(s.linear.input_names.begin(),
                                        s.linear.input_names.begin() + m);
  const json meta = {
      {"design", structured ? "lqr-structured" : "lqr"},
      {"description", structured ? "discrete LQR optimum (DARE) of the linear WADC model "
                                   "projected onto the WAMS pattern of the case"
                                 : "unstructured discrete LQR optimum (DARE) of the linear "
                                   "WADC model: a reference, not a WAMS-structured gain"},
      {"case", case_path},
      {"dt_s", s.linear.dt_s},
      {"q_weights_per_generator",
       {{"delta", q_weights[0]},
        {"omega", q_weights[1]},
        {"E", q_weights[2]},
        {"Efd", q_weights[3]}}},
      {"r_weight", r_weight},
      {"r_vsc_weight", sg_only ? json(nullptr) : json(r_vsc_weight.value_or(r_weight))},
      {"rows", inputs},
      {"columns", s.linear.state_names},
      {"units", UnitConventions()}};
  WriteFileAtomically(out.string() + ".json", meta.dump(2) + "\n");
  const ClosedLoop closed = CloseLoop(s.linear, k, Eigen::MatrixXd::Identity(4 * ng, 4 * ng));
  PrintModes(s.grid, ModesInBand(AnalyzeDiscreteModes(closed.a, s.linear.dt_s, *s.model), 0.1, 2.0),
             fmt::format("wrote {} ({}x{}); closed-loop modes of A - B K in 0.1-2 Hz:", out_path,
                         k.rows(), k.cols()));
}

// R's diagonal for K's rows: r on the SG inputs, r_vsc on the VSC inputs.
Eigen::VectorXd InputWeights(int rows, int num_generators, double r, double r_vsc) {
  Eigen::VectorXd weights = Eigen::VectorXd::Constant(rows, r);
  weights.tail(rows - num_generators).setConstant(r_vsc);
  return weights;
}

// The state names of the largest entries of a participation vector, largest first.
std::vector<std::string> LeadingStates(const Eigen::VectorXd& participation,
                                       const std::vector<std::string>& names, int count) {
  std::vector<int> order(participation.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int i, int j) { return participation(i) > participation(j); });
  std::vector<std::string> out;
  for (int i = 0; i < std::min<int>(count, order.size()); ++i) out.push_back(names[order[i]]);
  return out;
}

json CostJson(const LinearizedCase& s, const Eigen::MatrixXd& k, const GainCost& cost) {
  if (!cost.stable) {
    return {{"stable", false},
            {"cost", nullptr},
            {"fixed_x0Qx0", cost.fixed_cost()},
            {"unstable_growth_rate_per_s", cost.growth_rate_per_s},
            {"unstable_mode_states",
             LeadingStates(cost.unstable_participation, s.linear.state_names, 4)}};
  }
  const int ng = s.model->num_generators();
  json energy = json::object();
  for (int j = 0; j < k.rows(); ++j) energy[s.linear.input_names[j]] = cost.input_energy(j);
  // The state cost over t >= 1 (the t = 0 term is x0'Q x0, which no gain changes) by kind
  // of state: "G3.omega" is an omega.
  json by_kind = json::object();
  for (int i = 0; i < cost.state_cost.size(); ++i) {
    const std::string& name = s.linear.state_names[i];
    const std::string kind = name.substr(name.rfind('.') + 1);
    by_kind[kind] = by_kind.value(kind, 0.0) + cost.state_cost(i) - cost.initial_state_cost(i);
  }
  const double inputs = cost.input_energy.sum();
  by_kind["inputs"] = inputs;
  return {{"stable", true},
          {"cost", cost.total()},
          {"changeable", cost.changeable()},
          {"fixed_x0Qx0", cost.fixed_cost()},
          {"input_cost", inputs},
          {"input_energy", energy},
          {"vsc_input_cost_share",
           inputs > 0.0 ? cost.input_energy.tail(k.rows() - ng).sum() / inputs : 0.0},
          {"changeable_by_kind", by_kind}};
}

void RunCost(const std::string& case_path, const std::string& gain_path,
             const std::vector<double>& q_weights, double r_weight, double r_vsc_weight,
             bool as_json) {
  const LinearizedCase s = Linearize(case_path, ModelOrder::kFourth);
  const int ng = s.model->num_generators();
  const Eigen::MatrixXd k = LoadGain(gain_path, ng, static_cast<int>(s.grid.vscs.size()));
  // x0 = B_V w, w ~ N(0, I) on the exciter inputs: the training's disturbance.
  const Eigen::MatrixXd b_v = s.linear.b.leftCols(ng);
  const Eigen::VectorXd q = Eigen::Map<const Eigen::Vector4d>(q_weights.data()).replicate(ng, 1);
  const GainCost cost = InfiniteHorizonCost(
      s.linear.a, s.linear.b, k, b_v * b_v.transpose(), q,
      InputWeights(static_cast<int>(k.rows()), ng, r_weight, r_vsc_weight), s.linear.dt_s);
  json out = CostJson(s, k, cost);
  out["gain"] = gain_path;
  if (as_json) {
    std::cout << out.dump(2) << '\n';
    return;
  }
  if (!cost.stable) {
    fmt::print("{}: A - B K is unstable, its fastest mode grows at {:+.4f} 1/s\n", gain_path,
               cost.growth_rate_per_s);
    return;
  }
  fmt::print("{}: expected cost {:.6g} (changeable part {:.6g}, x0'Q x0 {:.6g}, inputs {:.6g})\n",
             gain_path, cost.total(), cost.changeable(), cost.fixed_cost(),
             out["input_cost"].get<double>());
}

}  // namespace

void AddCostCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "cost", "expected infinite-horizon cost of u = -K x from x0 = B_V w on the design model");
  static std::string case_path, gain_path;
  static std::vector<double> q_weights{1.0, 1.0, 1.0, 1.0};
  static double r_weight = 1.0, r_vsc_weight = 1.0;
  static bool as_json = false;
  cmd->add_option("case", case_path, "case file (YAML)")->required();
  cmd->add_option("--gain", gain_path, "gain K.csv (inputs x 64 states)")->required();
  cmd->add_option("--q", q_weights, "state weights per generator: delta omega E Efd")->expected(4);
  cmd->add_option("--r", r_weight, "the SG inputs' weight in R")->check(CLI::PositiveNumber);
  auto* r_vsc_option = cmd->add_option("--r-vsc", r_vsc_weight, "the VSC inputs' (default --r)")
                           ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", as_json, "print JSON");
  cmd->callback([r_vsc_option] {
    RunCost(case_path, gain_path, q_weights, r_weight,
            r_vsc_option->count() ? r_vsc_weight : r_weight, as_json);
  });
}

void AddLqrCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("lqr", "the unstructured DARE-optimal gain (a reference)");
  static std::string case_path, out_path;
  static std::vector<double> q_weights{1.0, 1.0, 1.0, 1.0};
  static double r_weight = 1.0;
  static double r_vsc_weight = 1.0;
  static bool sg_only = false, structured = false;
  cmd->add_option("case", case_path, "case file (YAML)")->required();
  cmd->add_option("--out", out_path, "gain CSV to write (a .json of metadata beside it)")
      ->required();
  cmd->add_option("--q", q_weights, "state weights per generator: delta omega E Efd")->expected(4);
  cmd->add_option("--r", r_weight, "input weight (R = r I; the VSC inputs': --r-vsc)")
      ->check(CLI::PositiveNumber);
  auto* sg_only_flag =
      cmd->add_flag("--sg-only", sg_only, "exciter inputs only (16 rows), no VSCs");
  auto* r_vsc_option =
      cmd->add_option("--r-vsc", r_vsc_weight, "the VSC inputs' weight in R instead of --r's")
          ->check(CLI::PositiveNumber)
          ->excludes(sg_only_flag);
  cmd->add_flag("--structured", structured, "project onto the WAMS pattern of the case");
  cmd->callback([r_vsc_option] {
    RunLqr(case_path, out_path, q_weights, r_weight,
           r_vsc_option->count() ? std::optional<double>(r_vsc_weight) : std::nullopt, sg_only,
           structured);
  });
}

void AddPowerFlowCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("powerflow", "Newton-Raphson AC power flow of a case");
  static std::string case_path;
  static bool as_json = false;
  cmd->add_option("case", case_path, "case file (YAML)")->required();
  cmd->add_flag("--json", as_json, "print a JSON object instead of a table");
  cmd->callback([] { RunPowerFlow(case_path, as_json); });
}

void AddLinearizeCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("linearize", "A, B, A_c, B_c of the linear WADC model");
  static std::string case_path, out_dir;
  cmd->add_option("case", case_path, "case file (YAML)")->required();
  cmd->add_option("--out", out_dir, "output folder")->required();
  cmd->callback([] { RunLinearize(case_path, out_dir); });
}

void AddModesCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("modes", "eigenvalues, damping and participation");
  static std::string case_path, gain_path, order = "4th", exciters = "paper";
  static bool as_json = false, all = false;
  cmd->add_option("case", case_path, "case file (YAML)")->required();
  cmd->add_option("--gain", gain_path, "feedback gain K.csv (inputs x 64 states): A - B K");
  cmd->add_option("--model", order, "machine model")->check(CLI::IsMember({"4th", "6th"}));
  cmd->add_option("--exciters", exciters, "6th order: the paper's exciter or the data's")
      ->check(CLI::IsMember({"paper", "data"}));
  cmd->add_flag("--json", as_json, "print every mode as JSON");
  cmd->add_flag("--all", all, "table of every mode, not only 0.1-2 Hz");
  cmd->callback([] { RunModes(case_path, gain_path, order, exciters, as_json, all); });
}

}  // namespace wadc::cli
