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

// A design's file beside its gain: "<gain><suffix>" in the gains folder.
fs::path GainFile(const Settings& s, const std::string& design, const std::string& suffix) {
  const StudyDesign* d = s.study.Design(design);
  if (d == nullptr) throw InputError(s.study.file + ": no design '" + design + "' in designs");
  return fs::path(s.gains_dir) / (d->gain + suffix);
}

}  // namespace

std::map<std::string, DesignUnderTest> LoadDesigns(const Settings& s) {
  const Case grid = LoadCase(s.case_file);
  const int ng = static_cast<int>(grid.generators.size()), nv = static_cast<int>(grid.vscs.size());
  std::map<std::string, DesignUnderTest> designs;
  for (const StudyDesign& d : s.study.designs) {
    if (d.gain.empty()) {
      designs[d.name] = {d.name, "", Eigen::MatrixXd(), std::nullopt};
      continue;
    }
    const std::string file = GainFile(s, d.name, ".csv").string();
    if (!fs::exists(file)) {  // the studies that need it are not run (the report says so)
      spdlog::warn("{}: the gain of design {} is missing (scripts/ship-designs.sh trains it)", file,
                   d.name);
      continue;
    }
    // A compensator (DC-15, DC-30) wraps the risk-neutral VSC gain: it restores the undelayed
    // loop that gain was designed for; the estimation errors are drawn per link and scenario.
    designs[d.name] = {d.name, file, LoadGain(file, ng, nv), d.compensator};
  }
  for (const std::string& name : s.study.required) {
    if (!designs.count(name)) {
      throw InputError("--gains " + s.gains_dir + ": no gain of design " + name + " (expected " +
                       GainFile(s, name, ".csv").string() + ")");
    }
  }
  return designs;
}

namespace {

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
  const std::string wadc = ProgramPath("wadc");
  // Each gain once, from the first design that names its training (VSC-OP reuses VSC's).
  std::vector<const StudyDesign*> trained;
  std::set<std::string> stems;
  for (const StudyDesign& d : s.study.designs) {
    if (!d.train.empty() && stems.insert(d.gain).second) trained.push_back(&d);
  }
  const auto start = std::chrono::steady_clock::now();
  int done = 0;
  for (std::size_t n = 0; n < trained.size(); ++n) {
    const StudyDesign& d = *trained[n];
    const fs::path run = runs / d.gain;
    if (!fs::exists(run / "K.csv")) {
      const double elapsed = SecondsSince(start);
      spdlog::info("designs: training {} ({}/{}){}", d.gain, n + 1, trained.size(),
                   done > 0
                       ? fmt::format(", about {:.0f} s left", elapsed / done * (trained.size() - n))
                       : "");
      fs::remove_all(run);  // a training killed before its K starts again
      TrainDesign(s, d.train, run, runs / (d.gain + ".log"));
      ++done;
    }
    CopyFile(run / "K.csv", gains / (d.gain + ".csv"));
    CopyFile(run / "curve.csv", gains / (d.gain + ".curve.csv"));
    const fs::path evaluation = gains / (d.gain + ".evaluation.json");
    if (!fs::exists(evaluation)) {
      const TrainingScenario judge = LoadTrainingScenario(d.judged_by);
      const fs::path partial = evaluation.string() + ".tmp";
      // By evaluate's defaults, as every shipped design is judged; the pair's c only sets L.
      RunOrThrow(fmt::format("'{}' evaluate '{}' --gain '{}' --c {} --json", wadc, judge.case_file,
                             (gains / (d.gain + ".csv")).string(), judge.tolerance_c),
                 partial, runs / (d.gain + ".evaluation.log"));
      fs::rename(partial, evaluation);
    }
  }
  return gains.string();
}

void WriteTraces(const Settings& s, const std::map<std::string, DesignUnderTest>& designs) {
  for (const TraceSpec& t : s.study.traces) {
    if (!fs::exists(fs::path(s.out) / "results" / (t.study + ".csv"))) {
      spdlog::info("traces: {} left out, study {} did not run", t.figure, t.study);
      continue;
    }
    const Rows rows = StudyRows(s, t.study);
    std::vector<std::string> present;
    for (const std::string& d : t.designs) {
      if (designs.count(d)) present.push_back(d);
    }
    if (present.empty()) continue;
    std::vector<Curve> curves;
    if (!t.set.empty()) {
      curves = Compared(rows, t.set, present);
    } else {  // one design, each bound its worst scenario
      for (const std::string& set : t.worst_of) {
        const std::string column = fmt::format("h_max={:.2f}", s.study.Set(set).max_delay_s);
        curves.push_back({column, set, WorstScenario(rows, set, present), present.front()});
      }
    }
    WriteTrace(s, designs, t.figure, t.caption, curves);
  }
}

void WriteModes(const Settings& s, const std::map<std::string, DesignUnderTest>& designs) {
  const LinearizedCase lc = LinearizeCase(LoadCase(s.case_file), ModelOrder::kFourth,
                                          ExciterChoice::kPaper, kControlStepS);
  std::string csv = "design,real,imag,freq_hz,damping,inter_area\n";
  std::vector<std::string> names = {"open-loop"};
  names.insert(names.end(), s.study.modes.begin(), s.study.modes.end());
  for (const std::string& name : names) {
    if (name != "open-loop" && !designs.count(name)) continue;  // its gain is missing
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
  for (const std::string& name : s.study.curves) {
    const fs::path curve = GainFile(s, name, ".curve.csv");
    if (fs::exists(curve)) CopyFile(curve, curves / (name + ".curve.csv"));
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
  for (const std::string& name : s.study.risk) {
    const fs::path file = GainFile(s, name, ".evaluation.json");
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
  const std::string& set = s.study.dds_set;
  Rows runs;  // every study's runs on the set
  for (const StudySpec& study : s.study.studies) {
    const fs::path csv = fs::path(s.out) / "results" / (study.name + ".csv");
    if (!fs::exists(csv)) continue;
    for (auto& row : ReadRows(csv.string())) {
      if (row.at("set") == set) runs.push_back(std::move(row));
    }
  }
  const double nominal_hz = LoadCase(s.case_file).frequency_hz;
  // What the network path adds in realtime: grid_sim's tick lateness and the age of the
  // commands it applied (99th percentiles; lockstep has no clock to be late against).
  std::string csv =
      "design,scenario,run,msfd_coi_hz2,peak_bus3_hz,seen_freq_hz,seen_damping,completed,"
      "tick_lateness_ms_p99,command_age_steps_p99,command_age_s_p99\n";
  const int total =
      2 * s.profile.dds_worst_per_design * static_cast<int>(s.profile.dds_designs.size());
  int done = 0, ran = 0;  // ran: this time, not found done before (the pace of the estimate)
  const auto start = std::chrono::steady_clock::now();
  for (const std::string& name : s.profile.dds_designs) {
    std::vector<std::pair<double, const std::map<std::string, std::string>*>> ranked;
    std::set<std::string> seen;  // a design on the set in two studies ran the same
    for (const auto& row : runs) {
      if (row.at("design") == name && seen.insert(row.at("scenario")).second)
        ranked.push_back({Severity(row), &row});
    }
    std::sort(ranked.begin(), ranked.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    ranked.resize(std::min<std::size_t>(ranked.size(), s.profile.dds_worst_per_design));
    for (const auto& [severity, row] : ranked) {
      const std::string& scenario = row->at("scenario");
      // The age in seconds, to hold against the design's delay margin.
      const double step_s = LoadScenario(ScenarioFile(s, set, scenario)).step_s;
      csv += fmt::format("{},{},in-process,{},{},{},{},{},,,\n", name, scenario,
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
              "dds: {} on {}/{} in {} (run {} of {}{})", name, set, scenario,
              realtime ? "realtime" : "lockstep", done + 1, total,
              ran > 0 ? fmt::format(", about {:.0f} s left", elapsed / ran * (total - done)) : "");
          // A process of its own per run: Fast DDS keeps the XML profiles a process loaded.
          const std::string command =
              fmt::format("'{}' launch '{}' --out '{}' --no-plot > '{}' 2>&1", ProgramPath("wadc"),
                          LaunchScenario(s, set, scenario, designs.at(name), realtime, dir),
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
        const std::string age = percentile("command_age_steps_p99");
        csv += fmt::format(
            "{},{},{},{},{},{},{},{:d},{},{},{}\n", name, scenario,
            realtime ? "realtime" : "lockstep", Number(m.at("msfd_coi_hz2").get<double>()),
            Number(PeakBus3(dir / "run" / "trajectory.csv", nominal_hz)),
            seen.empty() ? "" : Number(seen[0].at("freq_hz").get<double>()),
            seen.empty() ? "" : Number(seen[0].at("damping").get<double>()),
            grid.at("failure").get<std::string>().empty(), percentile("tick_lateness_ms_p99"), age,
            age.empty() ? "" : Number(std::stod(age) * step_s));
      }
    }
  }
  WriteFileAtomically((fs::path(s.out) / "dds.csv").string(), csv);
}

}  // namespace wadc::cli::reproduce
