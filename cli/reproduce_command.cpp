// wadc reproduce [--profile quick|paper] --out DIR: the test sets, the sweeps of every design
// over them, and the outputs of Section V (cli/reproduce_outputs.cpp), then the report.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli/commands.hpp"
#include "cli/launch.hpp"
#include "cli/reproduce.hpp"
#include "cli/shared_memory.hpp"
#include "cli/worker_processes.hpp"
#include "core/control/structured_gain.hpp"
#include "core/error.hpp"
#include "core/experiments/sweep.hpp"
#include "core/io/atomic_file.hpp"
#include "core/learning/training_scenario.hpp"
#include "process/run_app.hpp"
#include "scenario_worker/scenario_run_service.hpp"

namespace wadc::cli::reproduce {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string SetDir(const Settings& s, const std::string& set) {
  return (fs::path(s.out) / "sets" / set).string();
}

Rows ReadRows(const std::string& csv) {
  std::ifstream in(csv);
  if (!in) throw InputError(csv + ": cannot read");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::istringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  Rows rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::istringstream fields(line);
    for (const std::string& column : header) {
      std::string value;
      std::getline(fields, value, ',');
      row[column] = value;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

namespace {

nlohmann::json WriteSets(const Settings& s) {
  const Case grid = LoadCase(s.case_file);
  nlohmann::json sets = nlohmann::json::object();
  for (TestSetSpec spec : s.study.sets) {
    // Every set has the run's seed: common random numbers (core/experiments/test_sets.hpp),
    // so scenario n is the same draw at every level of every study and levels compare paired.
    spec.count = s.profile.scenarios_per_set;
    spec.seed = s.seed;
    const std::string dir = SetDir(s, spec.name);
    const fs::path summary = fs::path(dir) / "set.json";
    if (!fs::exists(summary)) WriteTestSet(GenerateTestSet(grid, spec), s.case_file, dir);
    sets[spec.name] = nlohmann::json::parse(std::ifstream(summary));
  }
  return sets;
}

std::vector<SweepJob> JobsOf(const Settings& s, const StudySpec& study,
                             const std::vector<std::string>& design_order) {
  std::vector<SweepJob> jobs;
  for (const auto& [set, set_level] : study.sets) {
    const Rows index = ReadRows((fs::path(SetDir(s, set)) / "index.csv").string());
    for (const auto& row : index) {
      if (!row.at("excluded").empty()) continue;
      for (const auto& [design, design_level] : study.designs) {
        const int d = static_cast<int>(std::find(design_order.begin(), design_order.end(), design) -
                                       design_order.begin());
        jobs.push_back({study.name, set, std::isnan(design_level) ? set_level : design_level,
                        row.at("scenario"), (fs::path(SetDir(s, set)) / row.at("file")).string(),
                        d});
      }
    }
  }
  return jobs;
}

// "delay: 120/210 runs (0 resumed), 35 s, about 26 s left", every 10 s and at the end.
std::function<void(int, int, int)> ProgressOf(const std::string& study) {
  const auto start = Clock::now();
  auto last = std::make_shared<Clock::time_point>(start);
  return [=](int done, int total, int resumed) {
    const auto now = Clock::now();
    if (done < total && now - *last < std::chrono::seconds(10)) return;
    *last = now;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const double rate = (done - resumed) / std::max(elapsed, 1e-9);
    spdlog::info("{}: {}/{} runs ({} resumed), {:.0f} s, about {:.0f} s left", study, done, total,
                 resumed, elapsed, rate > 0 ? (total - done) / rate : 0.0);
  };
}

// Where the sweeps' runs go: this process, or (--workers N) the N scenario workers it starts
// here and any other that joins the domain, for every study; they start with the first run
// to do (a resumed folder whose tables are done needs none) and end with this object.
class SweepRuns {
 public:
  explicit SweepRuns(const Settings& s) : s_(s) {}
  ~SweepRuns() {
    if (!client_) return;
    client_.reset();  // the workers see the sweep leave and end
    EndWorkers(group_, 10.0);
    bool killed = false;
    for (const ProcessGroup::Exit& e : group_.exits()) {
      if (e.code != 0)
        spdlog::warn("sweep: {} ended with {} (its log: {}/workers/{}.log)", e.name, e.code, s_.out,
                     e.name);
      killed = killed || e.signaled;
    }
    try {
      if (killed) RemoveStaleSharedMemory(s_.domain);  // what a killed worker's participant left
    } catch (const std::exception& e) {  // a destructor, maybe unwinding: say it, throw nothing
      spdlog::warn("sweep: shared memory of domain {} not cleaned: {}", s_.domain, e.what());
    }
  }

  RunsFn runs() {
    if (s_.workers == 0) return {};
    return [this](const std::vector<SweepRun>& runs, double r, int watched, const RunDone& done) {
      if (runs.empty()) return;
      if (!client_) Start();
      client_->Runs()(runs, r, watched, done);
    };
  }

 private:
  void Start() {
    const std::string program = ProgramPath("scenario_worker");
    const fs::path dir = fs::path(s_.out) / "workers";
    StartWorkers(
        group_, s_.workers,
        [&](const std::string& name) {
          std::vector<std::string> argv = {program,
                                           "--name",
                                           name,
                                           "--domain",
                                           std::to_string(s_.domain),
                                           "--run-dir",
                                           (dir / name).string()};
          if (!s_.participant.empty())
            argv.insert(argv.end(), {"--participant", fs::absolute(s_.participant).string()});
          return argv;
        },
        dir.string());
    scenario_worker::ScenarioServiceOptions options;
    options.domain_id = s_.domain;
    options.profile_files = scenario_worker::ScenarioServiceProfileFiles(s_.participant);
    options.workers = s_.workers;
    client_ = std::make_unique<scenario_worker::SweepOverDds>(options);
  }

  const Settings& s_;
  ProcessGroup group_;
  std::unique_ptr<scenario_worker::SweepOverDds> client_;
};

nlohmann::json RunStudies(const Settings& s,
                          const std::map<std::string, DesignUnderTest>& designs) {
  SweepRuns where(s);
  std::vector<std::string> order;
  std::vector<DesignUnderTest> list;
  for (const auto& [name, design] : designs) {
    order.push_back(name);
    list.push_back(design);
  }
  fs::create_directories(fs::path(s.out) / "results");
  nlohmann::json timing = nlohmann::json::object();
  for (const StudySpec& study : s.study.studies) {
    std::string missing;
    for (const auto& [design, level] : study.designs) {
      if (!designs.count(design)) missing += (missing.empty() ? "" : ", ") + design;
    }
    if (!missing.empty()) {
      spdlog::warn("{}: not run, no gain of {}", study.name, missing);
      timing[study.name] = {{"not_run", "no gain of " + missing}};
      continue;
    }
    const auto start = Clock::now();
    const std::vector<SweepJob> jobs = JobsOf(s, study, order);
    spdlog::info("{}: {} runs of {} designs on the 6th-order plant", study.name, jobs.size(),
                 study.designs.size());
    SweepOptions options;
    options.r = kShippedInputWeight;
    options.threads = s.threads;
    options.runs = where.runs();
    options.progress = ProgressOf(study.name);
    const int ran = RunSweep(jobs, list, options,
                             (fs::path(s.out) / "results" / (study.name + ".csv")).string());
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    // The pace of the run that did the work, kept beside its table: a resumed run that
    // finds the table done reports it, not its own zero.
    const fs::path pace = fs::path(s.out) / "results" / (study.name + ".json");
    if (ran > 0 || !fs::exists(pace)) {
      const nlohmann::json measured = {{"runs", jobs.size()},
                                       {"ran", ran},
                                       {"wall_s", wall},
                                       {"runs_per_s", ran > 0 ? ran / wall : 0.0}};
      WriteFileAtomically(pace.string(), measured.dump(2) + "\n");
    }
    timing[study.name] = nlohmann::json::parse(std::ifstream(pace));
    timing[study.name]["ran_now"] = ran;
  }
  return timing;
}

int RunReport(const Settings& s) {
  const std::string tool = std::string(WADC_TOOLS_DIR) + "/section5_report.py";
  const std::string command = "/usr/bin/python3 '" + tool + "' '" + s.out + "'";
  spdlog::info("report: {}", command);
  return std::system(command.c_str());
}

template <typename Stage>
double Timed(const char* name, Stage stage) {
  const auto start = Clock::now();
  spdlog::info("stage {} ...", name);
  stage();
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What the folder's sets and results were made with: a resumed run must use the same, or it
// would mix two experiments in one folder.
void ClaimFolder(const Settings& s) {
  const nlohmann::json made = {
      {"seed", s.seed},
      {"sets", "paired: one seed for every set"},
      {"scenarios_per_set", s.profile.scenarios_per_set},
      {"case", fs::absolute(s.case_file).string()},
      {"retrain", s.profile.retrain},
      {"gains", s.profile.retrain ? "retrained" : fs::absolute(s.gains_dir).string()}};
  const fs::path file = fs::path(s.out) / "settings.json";
  if (fs::exists(file)) {
    const nlohmann::json before = nlohmann::json::parse(std::ifstream(file));
    if (before != made) {
      throw InputError(s.out + ": made with " + before.dump() + ", not " + made.dump() +
                       "; give another --out (or the same settings to resume)");
    }
    return;
  }
  WriteFileAtomically(file.string(), made.dump(2) + "\n");
}

void Run(Settings s) {
  const auto start = Clock::now();
  fs::create_directories(s.out);
  ClaimFolder(s);
  double retrain_s = 0.0;
  if (s.profile.retrain) retrain_s = Timed("designs", [&] { s.gains_dir = RetrainDesigns(s); });
  // The report reads the study the run was made with.
  std::ifstream study_text(s.study.file);
  WriteFileAtomically((fs::path(s.out) / "study.yaml").string(),
                      std::string(std::istreambuf_iterator<char>(study_text), {}));
  nlohmann::json manifest = {
      {"study", fs::absolute(s.study.file).string()},
      {"profile", s.profile.name},
      {"scenarios_per_set", s.profile.scenarios_per_set},
      {"seed", s.seed},
      {"case", s.case_file},
      {"gains", s.gains_dir},
      {"threads",
       s.threads > 0 ? s.threads : static_cast<int>(std::thread::hardware_concurrency())},
      {"workers", s.workers},
      {"plant", "6th-order, the paper's exciters, 20 s, step 0.01 s"},
      {"disturbance", "one-step impulse N(0, 1 pu^2) on every SG's exciter reference"},
      {"pairing",
       "every set from the run's seed: scenario n has the same "
       "impulse, link u_i (delay u_i h_max) and loss draws "
       "at every level"},
      {"packet_loss_models",
       {{"packet_loss", "per link and step (the project's)"},
        {"packet_loss_slot", "one draw per step for all links (the paper's)"}}},
      {"input_weight_r", kShippedInputWeight}};
  nlohmann::json stages = nlohmann::json::object();
  if (s.profile.retrain) stages["designs"] = retrain_s;
  stages["sets"] = Timed("sets", [&] { manifest["sets"] = WriteSets(s); });
  const std::map<std::string, DesignUnderTest> designs = LoadDesigns(s);
  nlohmann::json gains = nlohmann::json::object();
  for (const auto& [name, d] : designs) {
    gains[name] = {
        {"gain", d.gain_file.empty() ? "none (no WADC)" : d.gain_file},
        {"delay_compensator_max_error", d.compensator ? d.compensator->max_relative_error : 0.0}};
  }
  manifest["designs"] = gains;
  stages["sweeps"] = Timed("sweeps", [&] { manifest["sweeps"] = RunStudies(s, designs); });
  stages["traces"] = Timed("traces", [&] { WriteTraces(s, designs); });
  stages["modes"] = Timed("modes", [&] { WriteModes(s, designs); });
  stages["curves"] = Timed("curves and risk", [&] { WriteCurvesAndRisk(s); });
  if (s.dds) stages["dds"] = Timed("dds", [&] { RunOverDds(s, designs); });
  manifest["stage_wall_s"] = stages;
  WriteFileAtomically((fs::path(s.out) / "manifest.json").string(), manifest.dump(2) + "\n");
  if (s.report && RunReport(s) != 0) {
    throw SolverError("tools/section5_report.py failed on " + s.out + " (the CSVs are in place)");
  }
  manifest["wall_s"] = std::chrono::duration<double>(Clock::now() - start).count();
  WriteFileAtomically((fs::path(s.out) / "manifest.json").string(), manifest.dump(2) + "\n");
  fmt::print("reproduced Section V ({} profile) in {:.0f} s: {}/report.md\n", s.profile.name,
             manifest["wall_s"].get<double>(), s.out);
}

}  // namespace
}  // namespace wadc::cli::reproduce

namespace wadc::cli {

void AddReproduceCommand(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("reproduce", "the paper's Section V: test sets, sweeps, figures, report");
  static std::string profile = "quick";
  // The shipped study file wherever the command runs from.
  static std::string study = reproduce::DefaultStudyFile();
  static reproduce::Settings s;
  static bool no_dds = false, no_report = false, retrain = false, no_retrain = false;
  static int scenarios = 0;
  cmd->add_option("--study", study,
                  "study file: designs, sets, studies, figures, profiles (docs/reproduce.md)")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  cmd->add_option("--profile", profile,
                  "a profile of the study: quick (10 scenarios per set) "
                  "or paper (100) in the shipped one")
      ->capture_default_str();
  cmd->add_option("--out", s.out, "run folder (a second run resumes it)")->required();
  cmd->add_option("--case", s.case_file, "case file (default: the study's)");
  cmd->add_option("--gains", s.gains_dir,
                  "folder of the designs' gains and evaluations (default: the study's)");
  cmd->add_option("--scenarios", scenarios, "scenarios per set instead of the profile's")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", s.seed, "seed of the test sets")->capture_default_str();
  cmd->add_option("--threads", s.threads, "threads of the sweeps (0: every core)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--domain", s.domain, "DDS domain of the distributed runs and the workers")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--workers", s.workers,
                  "run the sweeps on this many scenario_worker processes over DDS (and the SGDmax "
                  "trainings' rollouts on as many trainer workers); 0: in this process")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--participant", s.participant,
                  "Fast DDS participant profile of the sweep and its workers (default: loopback)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--retrain", retrain, "train every design first (the paper profile's default)");
  cmd->add_flag("--no-retrain", no_retrain, "use --gains, not retrained designs");
  cmd->add_flag("--no-dds", no_dds, "skip the runs over DDS");
  cmd->add_flag("--no-report", no_report, "skip tools/section5_report.py");
  cmd->callback([] {
    s.study = reproduce::LoadStudyFile(study);
    if (s.case_file.empty()) s.case_file = s.study.case_file;
    if (s.gains_dir.empty()) s.gains_dir = s.study.gains_dir;
    s.profile = s.study.ProfileNamed(profile);
    if (scenarios > 0) s.profile.scenarios_per_set = scenarios;
    if (retrain && no_retrain) throw InputError("--retrain and --no-retrain: expected one of them");
    if (retrain || no_retrain) s.profile.retrain = retrain;
    s.dds = !no_dds;
    s.report = !no_report;
    reproduce::Run(s);
  });
}

}  // namespace wadc::cli
