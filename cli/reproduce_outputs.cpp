// The outputs of `wadc reproduce` after its sweeps: the designs, the traces of the worst
// scenarios (Figs. 4-7, 11, 13), Table III's modes, the training curves and each design's
// risk (Fig. 3, Rc <= c), and the runs of the worst scenarios through the DDS processes.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "cli/launch.hpp"
#include "cli/reproduce.hpp"
#include "cli/worker_processes.hpp"
#include "comm/wams_profiles.hpp"
#include "core/analysis/linear_model.hpp"
#include "core/analysis/small_signal.hpp"
#include "core/control/structured_gain.hpp"
#include "core/control_step.hpp"
#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/matrix_io.hpp"
#include "core/learning/training_objective.hpp"
#include "core/learning/training_problem.hpp"
#include "core/learning/training_scenario.hpp"
#include "core/seeding.hpp"
#include "core/stopwatch.hpp"

namespace wadc::cli::reproduce {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kWatchedGenerator = 2;  // G3, at bus 3: the paper's figures

std::string Number(double x) {
  return std::isfinite(x) ? fmt::format("{:.10g}", x) : std::string();
}
double ToNumber(const std::string& text) {
  return text.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(text);
}
// A lost run is the worst there is: it ranks above any finite peak.
double Severity(const std::map<std::string, std::string>& row) {
  if (row.at("lost_synchronism") == "1") return std::numeric_limits<double>::infinity();
  const double peak = ToNumber(row.at("peak_bus3_hz"));
  return std::isnan(peak) ? std::numeric_limits<double>::infinity() : peak;
}

Rows StudyRows(const Settings& s, const std::string& study) {
  return ReadRows((fs::path(s.out) / "results" / (study + ".csv")).string());
}

// The scenario of `set` whose worst run among `designs` is the worst.
std::string WorstScenario(const Rows& rows, const std::string& set,
                          const std::vector<std::string>& designs) {
  std::map<std::string, double> worst;
  for (const auto& row : rows) {
    if (row.at("set") != set) continue;
    if (std::find(designs.begin(), designs.end(), row.at("design")) == designs.end()) continue;
    double& w = worst.emplace(row.at("scenario"), -1.0).first->second;
    w = std::max(w, Severity(row));
  }
  if (worst.empty()) throw InputError("no runs of set " + set + " in the results");
  return std::max_element(worst.begin(), worst.end(),
                          [](const auto& a, const auto& b) { return a.second < b.second; })
      ->first;
}

std::string ScenarioFile(const Settings& s, const std::string& set, const std::string& scenario) {
  return (fs::path(SetDir(s, set)) / (scenario + ".yaml")).string();
}

// One curve of a trace figure: a design on a scenario, bus 3's f - f_ref.
struct Curve {
  std::string column, set, scenario, design;
};

void WriteTrace(const Settings& s, const std::map<std::string, DesignUnderTest>& designs,
                const std::string& figure, const std::string& title,
                const std::vector<Curve>& curves) {
  std::vector<Eigen::VectorXd> series;
  Eigen::VectorXd time;
  json described = json::object();
  for (const Curve& c : curves) {
    Trajectory traj;
    const Scenario scenario = LoadScenario(ScenarioFile(s, c.set, c.scenario));
    RunDesign(scenario, designs.at(c.design), kShippedInputWeight, kWatchedGenerator, &traj);
    series.push_back(BusFrequencyDeviationHz(traj, kWatchedGenerator, scenario.grid.frequency_hz));
    if (series.back().size() > time.size()) {
      time.resize(series.back().size());
      for (int t = 0; t < time.size(); ++t) time(t) = traj.steps[t].time_s;
    }
    described[c.column] = fmt::format("{} on {}/{}{}", c.design, c.set, c.scenario,
                                      traj.lost_synchronism ? " (lost synchronism)" : "");
  }
  std::string csv = "time_s";
  for (const Curve& c : curves) csv += "," + c.column;
  csv += "\n";
  for (int t = 0; t < time.size(); ++t) {
    csv += Number(time(t));
    for (const Eigen::VectorXd& f : series)
      csv += "," + (t < f.size() ? Number(f(t)) : std::string());
    csv += "\n";
  }
  const fs::path dir = fs::path(s.out) / "traces";
  fs::create_directories(dir);
  WriteFileAtomically((dir / (figure + ".csv")).string(), csv);
  const json meta = {{"title", title},
                     {"set", curves.front().set},
                     {"scenario", curves.front().scenario},
                     {"signal", "bus-3 frequency deviation (Hz)"},
                     {"curves", described}};
  WriteFileAtomically((dir / (figure + ".json")).string(), meta.dump(2) + "\n");
}

// The same scenario for every design: the worst of the set among them.
std::vector<Curve> Compared(const Rows& rows, const std::string& set,
                            const std::vector<std::string>& designs) {
  const std::string scenario = WorstScenario(rows, set, designs);
  std::vector<Curve> curves;
  for (const std::string& d : designs) curves.push_back({d, set, scenario, d});
  return curves;
}

// An inter-area mode: in the inter-area band (0.1-1 Hz, where InterAreaModesSeen looks for
// them too) with its swinging generators in two areas or more. Above 1 Hz the modes of this
// case are between machines (even of neighbouring areas), local in the usual sense.
bool InterArea(const Mode& mode, const Case& grid) {
  constexpr double kInterAreaMaxHz = 1.0;
  if (mode.freq_hz > kInterAreaMaxHz) return false;
  std::set<int> areas;
  for (const std::vector<int>* group : {&mode.group_a, &mode.group_b}) {
    for (int g : *group) areas.insert(grid.AreaOfGenerator(g));
  }
  return areas.size() >= 2;
}

// Gain files of the designs, and each design's evaluation beside it.
const std::map<std::string, std::string>& GainFiles() {
  static const std::map<std::string, std::string> files = {
      {"SG", "sg"},
      {"SG-Risk", "sg-risk"},
      {"VSC", "vsc"},
      {"VSC-Risk", "vsc-risk"},
      {"SG-Risk-offline", "sg-risk-offline"},
      {"VSC-Risk-offline", "vsc-risk-offline"},
      {"DC-15", "vsc"},
      {"DC-30", "vsc"},
      {"VSC-Risk-c0.2", "vsc-risk-c0.2"},
      {"VSC-Risk-c0.4", "vsc-risk-c0.4"},
      {"VSC-Risk-c0.8", "vsc-risk-c0.8"},
      {"VSC-Risk-offline-c0.2", "vsc-risk-offline-c0.2"},
      {"VSC-Risk-offline-c0.4", "vsc-risk-offline-c0.4"},
      {"VSC-Risk-offline-c0.8", "vsc-risk-offline-c0.8"},
      {"VSC-OP", "vsc"},
      {"VSC-Risk-OP", "vsc-risk"},
      {"VSC-Risk-offline-OP", "vsc-risk-offline"},
      {"VSC-PL", "vsc"},
      {"VSC-Risk-PL", "vsc-risk-pl"},
      {"VSC-Risk-offline-PL", "vsc-risk-offline-pl"}};
  return files;
}

}  // namespace

std::map<std::string, DesignUnderTest> LoadDesigns(const Settings& s) {
  const Case grid = LoadCase(s.case_file);
  const int ng = static_cast<int>(grid.generators.size()), nv = static_cast<int>(grid.vscs.size());
  std::map<std::string, DesignUnderTest> designs;
  designs["no-WADC"] = {"no-WADC", "", Eigen::MatrixXd(), std::nullopt};
  for (const auto& [name, stem] : GainFiles()) {
    const std::string file = (fs::path(s.gains_dir) / (stem + ".csv")).string();
    if (!fs::exists(file)) {  // the studies that need it are not run (the report says so)
      spdlog::warn("{}: the gain of design {} is missing (scripts/ship-designs.sh trains it)", file,
                   name);
      continue;
    }
    designs[name] = {name, file, LoadGain(file, ng, nv), std::nullopt};
  }
  // Table II's four designs are what every figure compares: without them nothing runs.
  for (const char* name : {"SG", "SG-Risk", "VSC", "VSC-Risk"}) {
    if (!designs.count(name)) {
      throw InputError("--gains " + s.gains_dir + ": no gain of design " + name + " (expected " +
                       (fs::path(s.gains_dir) / (GainFiles().at(name) + ".csv")).string() + ")");
    }
  }
  // DC-15 and DC-30 wrap the risk-neutral VSC gain: the compensator restores the undelayed
  // loop that gain was designed for; the estimation errors are drawn per link and scenario.
  if (designs.count("DC-15")) designs["DC-15"].compensator = DelayCompensatorSpec{0.15, 15};
  if (designs.count("DC-30")) designs["DC-30"].compensator = DelayCompensatorSpec{0.30, 30};
  return designs;
}

namespace {

// Each design's training scenario (under scenarios/train/) and the one whose c and losses
// judge it: a neutral design at its risk twin's c, so that L and lambda are the pair's.
struct Training {
  std::string stem, scenario, judged_by;
};
const std::vector<Training>& Trainings() {
  static const std::vector<Training> t = {
      {"sg", "sg.yaml", "sg-risk.yaml"},
      {"sg-risk", "sg-risk.yaml", "sg-risk.yaml"},
      {"vsc", "vsc.yaml", "vsc-risk.yaml"},
      {"vsc-risk", "vsc-risk.yaml", "vsc-risk.yaml"},
      {"sg-risk-offline", "sg-risk-offline.yaml", "sg-risk-offline.yaml"},
      {"vsc-risk-offline", "vsc-risk-offline.yaml", "vsc-risk-offline.yaml"},
      {"vsc-risk-c0.2", "extra/vsc-risk-c0.2.yaml", "extra/vsc-risk-c0.2.yaml"},
      {"vsc-risk-c0.4", "extra/vsc-risk-c0.4.yaml", "extra/vsc-risk-c0.4.yaml"},
      {"vsc-risk-c0.8", "extra/vsc-risk-c0.8.yaml", "extra/vsc-risk-c0.8.yaml"},
      {"vsc-risk-pl", "extra/vsc-risk-pl.yaml", "extra/vsc-risk-pl.yaml"},
      {"vsc-risk-offline-c0.2", "extra/vsc-risk-offline-c0.2.yaml",
       "extra/vsc-risk-offline-c0.2.yaml"},
      {"vsc-risk-offline-c0.4", "extra/vsc-risk-offline-c0.4.yaml",
       "extra/vsc-risk-offline-c0.4.yaml"},
      {"vsc-risk-offline-c0.8", "extra/vsc-risk-offline-c0.8.yaml",
       "extra/vsc-risk-offline-c0.8.yaml"},
      {"vsc-risk-offline-pl", "extra/vsc-risk-offline-pl.yaml", "extra/vsc-risk-offline-pl.yaml"}};
  return t;
}

// Runs `command` with its output to `out` and its log to `log`.
void RunOrThrow(const std::string& command, const fs::path& out, const fs::path& log) {
  const std::string line = command + " > '" + out.string() + "' " +
                           (out == log ? std::string("2>&1") : "2> '" + log.string() + "'");
  if (std::system(line.c_str()) != 0) {
    throw SolverError("`" + command + "` failed; " + log.string() + " says why");
  }
}

// `wadc train SCENARIO --out RUN`. An SGDmax training's rollouts go to --workers rollout
// workers started here (`wadc train --workers N` waits for them); an L-BFGS design has no
// rollouts to spread: its gradient is exact, computed in the one process.
void TrainDesign(const Settings& s, const std::string& scenario, const fs::path& run,
                 const fs::path& log) {
  const std::string command =
      fmt::format("'{}' train '{}' --out '{}'", ProgramPath("wadc"), scenario, run.string());
  if (s.workers == 0 || LoadTrainingScenario(scenario).exact_design) {
    RunOrThrow(command, log, log);
    return;
  }
  std::vector<std::string> dds = {"--domain", std::to_string(s.domain)};
  if (!s.participant.empty())
    dds.insert(dds.end(), {"--participant", fs::absolute(s.participant).string()});
  ProcessGroup group;
  const std::string trainer = ProgramPath("trainer");
  StartWorkers(
      group, s.workers,
      [&](const std::string& name) {
        std::vector<std::string> argv = {trainer, "worker", scenario, "--name", name};
        argv.insert(argv.end(), dds.begin(), dds.end());
        return argv;
      },
      run.string() + "-workers");
  std::string distributed = command + fmt::format(" --workers {}", s.workers);
  for (const std::string& a : dds) distributed += " '" + a + "'";
  RunOrThrow(distributed, log, log);
  EndWorkers(group, 10.0);  // they end when the trainer finishes
}

void CopyFile(const fs::path& from, const fs::path& to) {
  std::ifstream in(from);
  if (!in) throw InputError(from.string() + ": cannot read");
  WriteFileAtomically(to.string(), std::string(std::istreambuf_iterator<char>(in), {}));
}

}  // namespace

std::string RetrainDesigns(const Settings& s) {
  const fs::path gains = fs::path(s.out) / "gains", runs = fs::path(s.out) / "designs";
  fs::create_directories(gains);
  fs::create_directories(runs);
  const std::string train = std::string(WADC_SOURCE_DIR) + "/scenarios/train/";
  const std::string wadc = ProgramPath("wadc");
  const auto start = std::chrono::steady_clock::now();
  int trained = 0;
  for (std::size_t n = 0; n < Trainings().size(); ++n) {
    const Training& t = Trainings()[n];
    const fs::path run = runs / t.stem;
    if (!fs::exists(run / "K.csv")) {
      const double elapsed = SecondsSince(start);
      spdlog::info("designs: training {} ({}/{}){}", t.stem, n + 1, Trainings().size(),
                   trained > 0 ? fmt::format(", about {:.0f} s left",
                                             elapsed / trained * (Trainings().size() - n))
                               : "");
      fs::remove_all(run);  // a training killed before its K starts again
      TrainDesign(s, train + t.scenario, run, runs / (t.stem + ".log"));
      ++trained;
    }
    CopyFile(run / "K.csv", gains / (t.stem + ".csv"));
    CopyFile(run / "curve.csv", gains / (t.stem + ".curve.csv"));
    const fs::path evaluation = gains / (t.stem + ".evaluation.json");
    if (!fs::exists(evaluation)) {
      const TrainingScenario judge = LoadTrainingScenario(train + t.judged_by);
      const fs::path partial = evaluation.string() + ".tmp";
      // By evaluate's defaults, as every shipped design is judged; the pair's c only sets L.
      RunOrThrow(fmt::format("'{}' evaluate '{}' --gain '{}' --c {} --json", wadc, judge.case_file,
                             (gains / (t.stem + ".csv")).string(), judge.tolerance_c),
                 partial, runs / (t.stem + ".evaluation.log"));
      fs::rename(partial, evaluation);
    }
  }
  return gains.string();
}

void WriteTraces(const Settings& s, const std::map<std::string, DesignUnderTest>& designs) {
  const Rows delay = StudyRows(s, "delay");
  WriteTrace(s, designs, "fig4",
             "VSC-Risk vs the delay-compensated DC-15 and DC-30, the worst 0.10 s scenario",
             Compared(delay, "delay-0.10", {"VSC-Risk", "DC-15", "DC-30", "VSC-Risk-offline"}));
  std::vector<Curve> by_delay;
  for (const char* set : {"delay-0.02", "delay-0.06", "delay-0.10"}) {
    const std::string h = std::string(set).substr(6);
    by_delay.push_back({"h_max=" + h, set, WorstScenario(delay, set, {"VSC-Risk"}), "VSC-Risk"});
  }
  WriteTrace(s, designs, "fig5", "VSC-Risk at three delay bounds, each its worst scenario",
             by_delay);
  WriteTrace(s, designs, "fig6",
             "VSC vs VSC-Risk (and its offline twin), the worst 0.10 s scenario",
             Compared(delay, "delay-0.10", {"VSC", "VSC-Risk", "VSC-Risk-offline"}));
  WriteTrace(s, designs, "fig7", "SG-Risk vs VSC-Risk (and their offline twins), the worst 0.10 s",
             Compared(delay, "delay-0.10",
                      {"SG-Risk", "VSC-Risk", "SG-Risk-offline", "VSC-Risk-offline"}));
  const auto ran = [&s](const std::string& study) {
    return fs::exists(fs::path(s.out) / "results" / (study + ".csv"));
  };
  if (ran("operating_point")) {
    WriteTrace(s, designs, "fig11",
               "VSC-OP vs VSC-Risk-OP at a 5 % operating-point perturbation with line outages",
               Compared(StudyRows(s, "operating_point"), "op-5",
                        {"VSC-OP", "VSC-Risk-OP", "VSC-Risk-offline-OP"}));
  }
  if (ran("packet_loss")) {
    WriteTrace(s, designs, "fig13", "VSC-PL vs VSC-Risk-PL at p = 5 % (losses per link and step)",
               Compared(StudyRows(s, "packet_loss"), "pl-5",
                        {"VSC-PL", "VSC-Risk-PL", "VSC-Risk-offline-PL"}));
  }
}

void WriteModes(const Settings& s, const std::map<std::string, DesignUnderTest>& designs) {
  const LinearizedCase lc = LinearizeCase(LoadCase(s.case_file), ModelOrder::kFourth,
                                          ExciterChoice::kPaper, kControlStepS);
  std::string csv = "design,real,imag,freq_hz,damping,inter_area\n";
  for (const std::string name :
       {"open-loop", "SG", "SG-Risk", "VSC", "VSC-Risk", "SG-Risk-offline", "VSC-Risk-offline"}) {
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(lc.linear.b.cols(), lc.linear.a.rows());
    if (name != "open-loop") k.topRows(designs.at(name).gain.rows()) = designs.at(name).gain;
    const Eigen::MatrixXd a = lc.linear.a - lc.linear.b * k;
    for (const Mode& m :
         ModesInBand(AnalyzeDiscreteModes(a, lc.linear.dt_s, *lc.model), 0.1, 2.0)) {
      csv += fmt::format("{},{},{},{},{},{:d}\n", name, Number(m.eigenvalue.real()),
                         Number(m.eigenvalue.imag()), Number(m.freq_hz), Number(m.damping),
                         InterArea(m, lc.grid));
    }
  }
  WriteFileAtomically((fs::path(s.out) / "modes.csv").string(), csv);
}

void WriteCurvesAndRisk(const Settings& s) {
  const fs::path curves = fs::path(s.out) / "curves";
  fs::create_directories(curves);
  for (const std::string name :
       {"SG", "SG-Risk", "VSC", "VSC-Risk", "SG-Risk-offline", "VSC-Risk-offline"}) {
    CopyFile(fs::path(s.gains_dir) / (GainFiles().at(name) + ".curve.csv"),
             curves / (name + ".curve.csv"));
  }
  // The no-WADC cost on the training's terms: the design model, the training disturbance.
  TrainingScenario t;
  t.case_file = s.case_file;
  t.r_weight = kShippedInputWeight;
  const LinearizedCase lc = DesignModel(t);
  const int ng = static_cast<int>(lc.grid.generators.size());
  const TrainingObjective objective(lc.linear, ng, t, nullptr, nullptr);
  const double r0 =
      objective.EvaluateExpected(Eigen::MatrixXd::Zero(lc.linear.b.cols(), 4 * ng)).cost.r0();
  WriteFileAtomically((curves / "no-wadc.json").string(), json{{"R0", r0}}.dump(2) + "\n");
  std::string rc = "design,R0,Rc,Rc_standard_error,c,lambda\n";
  for (const std::string name :
       {"SG", "SG-Risk", "VSC", "VSC-Risk", "SG-Risk-offline", "VSC-Risk-offline", "VSC-Risk-c0.2",
        "VSC-Risk-c0.4", "VSC-Risk-c0.8", "VSC-Risk-PL", "VSC-Risk-offline-c0.2",
        "VSC-Risk-offline-c0.4", "VSC-Risk-offline-c0.8", "VSC-Risk-offline-PL"}) {
    const fs::path file = fs::path(s.gains_dir) / (GainFiles().at(name) + ".evaluation.json");
    if (!fs::exists(file)) {
      spdlog::warn(
          "{}: no evaluation of {} (wadc evaluate ... --json writes it); left out of rc.csv",
          file.string(), name);
      continue;
    }
    const json e = json::parse(std::ifstream(file));
    rc += fmt::format("{},{},{},{},{},{}\n", name, Number(e.at("R0").get<double>()),
                      Number(e.at("Rc").get<double>()),
                      Number(e.at("Rc_standard_error").get<double>()),
                      Number(e.at("c").get<double>()), Number(e.at("lambda").get<double>()));
  }
  WriteFileAtomically((fs::path(s.out) / "rc.csv").string(), rc);
}

namespace {

// The test scenario as a launch scenario: its links as DDS profiles with its fixed delays,
// in lockstep over reliable links or in realtime over best-effort links emulated in the
// transport (the shipped realtime-emulated-links.yaml's setting).
std::string LaunchScenario(const Settings& s, const std::string& set, const std::string& scenario,
                           const DesignUnderTest& design, bool realtime, const fs::path& dir) {
  const Scenario test = LoadScenario(ScenarioFile(s, set, scenario));
  std::vector<double> delays;
  for (int h : ScenarioLinks(test).delay_steps) delays.push_back(h * test.step_s);
  const std::string qos = std::string(WADC_SOURCE_DIR) + "/scenarios/qos/";
  const std::string links =
      fs::absolute(dir / "links.xml").string();  // the scenario names it from its own folder
  comm::WriteFixedDelayProfiles(
      qos + (realtime ? "wams-h100ms-best-effort.xml" : "wams-h100ms.xml"), test.grid, delays,
      links);
  std::string yaml = fmt::format(
      "# {}/{} with {} over DDS ({}), written by wadc reproduce\n"
      "case: {}\nplant: {{model: 6th, exciters: paper}}\nhorizon_s: {}\nstep_s: {}\nseed: {}\n"
      "gain: {}\nchannel: {{qos: {}}}\n",
      set, scenario, design.name,
      realtime ? "realtime, links emulated in the transport" : "lockstep",
      fs::absolute(s.case_file).string(), test.horizon_s, test.step_s, test.seed,
      fs::absolute(design.gain_file).string(), links);
  yaml += realtime ? fmt::format(
                         "launch: {{mode: realtime, fail_safe: hold_last, command_deadline_s: 0.5, "
                         "domain: {}, participant: {}participant-emulated-links.xml}}\n",
                         s.domain, qos)
                   : fmt::format("launch: {{mode: lockstep, domain: {}}}\n", s.domain);
  yaml +=
      "disturbances:\n  - {type: impulse, channel: exciter, generators: all, amplitude: 1.0, "
      "random: true, start_s: 0}\n";
  const std::string file = (dir / "scenario.yaml").string();
  WriteFileAtomically(file, yaml);
  return file;
}

// bus 3's peak |f - f_ref| in a run's trajectory.csv.
double PeakBus3(const fs::path& csv, double nominal_hz) {
  return (ReadCsvColumns(csv.string(), {"f_bus3_hz"}).array() - nominal_hz).abs().maxCoeff();
}

}  // namespace

void RunOverDds(const Settings& s, const std::map<std::string, DesignUnderTest>& designs) {
  const Rows delay = StudyRows(s, "delay");
  const double nominal_hz = LoadCase(s.case_file).frequency_hz;
  // What the network path adds in realtime: grid_sim's tick lateness and the age of the
  // commands it applied (99th percentiles; lockstep has no clock to be late against).
  std::string csv =
      "design,scenario,run,msfd_coi_hz2,peak_bus3_hz,seen_freq_hz,seen_damping,completed,"
      "tick_lateness_ms_p99,command_age_steps_p99\n";
  const int total =
      2 * s.profile.dds_worst_per_design * static_cast<int>(s.profile.dds_designs.size());
  int done = 0, ran = 0;  // ran: this time, not found done before (the pace of the estimate)
  const auto start = std::chrono::steady_clock::now();
  for (const std::string& name : s.profile.dds_designs) {
    std::vector<std::pair<double, const std::map<std::string, std::string>*>> ranked;
    for (const auto& row : delay) {
      if (row.at("set") == "delay-0.10" && row.at("design") == name)
        ranked.push_back({Severity(row), &row});
    }
    std::sort(ranked.begin(), ranked.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    ranked.resize(std::min<std::size_t>(ranked.size(), s.profile.dds_worst_per_design));
    for (const auto& [severity, row] : ranked) {
      const std::string& scenario = row->at("scenario");
      csv += fmt::format("{},{},in-process,{},{},{},{},{},,\n", name, scenario,
                         row->at("msfd_coi_hz2"), row->at("peak_bus3_hz"), row->at("seen_freq_hz"),
                         row->at("seen_damping"), row->at("completed"));
      for (const bool realtime : {false, true}) {
        const fs::path dir =
            fs::path(s.out) / "dds" /
            fmt::format("{}-{}-{}", name, scenario, realtime ? "realtime" : "lockstep");
        fs::create_directories(dir);
        if (!fs::exists(dir / "run" / "summary.json")) {
          const double elapsed = SecondsSince(start);
          spdlog::info(
              "dds: {} on delay-0.10/{} in {} (run {} of {}{})", name, scenario,
              realtime ? "realtime" : "lockstep", done + 1, total,
              ran > 0 ? fmt::format(", about {:.0f} s left", elapsed / ran * (total - done)) : "");
          // A process of its own per run: Fast DDS keeps the XML profiles a process loaded.
          const std::string command = fmt::format(
              "'{}' launch '{}' --out '{}' --no-plot > '{}' 2>&1", ProgramPath("wadc"),
              LaunchScenario(s, "delay-0.10", scenario, designs.at(name), realtime, dir),
              (dir / "run").string(), (dir / "launch.log").string());
          const int code = std::system(command.c_str());
          ++ran;
          if (code != 0)
            spdlog::warn("dds: the run in {} ended with status {} (launch.log says why)",
                         dir.string(), code);
          if (!fs::exists(dir / "run" / "summary.json")) {
            throw SolverError(fmt::format("dds: {} wrote no summary.json; see {}", command,
                                          (dir / "launch.log").string()));
          }
        }
        ++done;
        const json summary = json::parse(std::ifstream(dir / "run" / "summary.json"));
        const json& grid = summary.at("grid_sim");
        const json& m = grid.at("measures");
        const json& seen = m.at("inter_area_modes_seen");
        const json& pace = grid.at("realtime");
        const auto percentile = [&](const char* key) {
          return realtime && pace.at(key).is_number() ? Number(pace.at(key).get<double>())
                                                      : std::string();
        };
        csv += fmt::format("{},{},{},{},{},{},{},{:d},{},{}\n", name, scenario,
                           realtime ? "realtime" : "lockstep",
                           Number(m.at("msfd_coi_hz2").get<double>()),
                           Number(PeakBus3(dir / "run" / "trajectory.csv", nominal_hz)),
                           seen.empty() ? "" : Number(seen[0].at("freq_hz").get<double>()),
                           seen.empty() ? "" : Number(seen[0].at("damping").get<double>()),
                           grid.at("failure").get<std::string>().empty(),
                           percentile("tick_lateness_ms_p99"), percentile("command_age_steps_p99"));
      }
    }
  }
  WriteFileAtomically((fs::path(s.out) / "dds.csv").string(), csv);
}

}  // namespace wadc::cli::reproduce
