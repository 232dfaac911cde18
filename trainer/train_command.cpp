#include "trainer/train_command.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <istream>
#include <nlohmann/json.hpp>

#include "comm/stop_signal.hpp"
#include "core/control/structured_gain.hpp"
#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/learning/training.hpp"
#include "core/learning/training_scenario.hpp"
#include "process/process_options.hpp"
#include "trainer/rollout_service.hpp"

namespace wadc::trainer {
namespace {

// One status line per iteration on a terminal, one line per 1 % otherwise (logs, CI).
class ProgressBar {
 public:
  void operator()(const IterationRecord& r, long total) {
    if (total <= 0) return Unbounded(r);
    total_seconds_ += r.seconds;
    ++done_;
    const bool tty = isatty(fileno(stderr));
    const long every = std::max(1L, total / 100);
    if (!tty && (r.iteration + 1) % every != 0 && r.iteration + 1 != total) return;
    const double per_it = total_seconds_ / static_cast<double>(done_);
    const double eta = per_it * static_cast<double>(total - r.iteration - 1);
    const int width = 24;
    const int filled = static_cast<int>(width * (r.iteration + 1) / std::max(1L, total));
    std::fprintf(stderr,
                 "%s[%s%s] %ld/%ld L %.5g R0 %.5g Rc %.4g lambda %g |G| %.3g %.0f ms/it ETA %s%s",
                 tty ? "\r" : "", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), r.iteration + 1, total,
                 r.at_k.lagrangian.value, r.at_k.cost.r0(), r.at_k.risk, r.at_k.lagrangian.lambda,
                 r.gradient_norm, 1e3 * per_it, Duration(eta).c_str(), tty ? "" : "\n");
    if (tty && r.iteration + 1 == total) std::fprintf(stderr, "\n");
  }

 private:
  // No end known (the converged design's L-BFGS): every record, with the time so far.
  static void Unbounded(const IterationRecord& r) {
    std::fprintf(stderr, "evaluation %ld L %.7g R0 %.7g Rc %.4g lambda %g |G| %.3g %s\n",
                 r.iteration, r.at_k.lagrangian.value, r.at_k.cost.r0(), r.at_k.risk,
                 r.at_k.lagrangian.lambda, r.gradient_norm, Duration(r.seconds).c_str());
  }
  static std::string Duration(double s) {
    const long t = static_cast<long>(s);
    return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
  }
  double total_seconds_ = 0.0;
  long done_ = 0;
};

// Where the rollouts run: the rollout workers over DDS (--workers N), or this process.
struct RolloutOptions {
  int workers = 0;
  int domain = 0;
  std::string participant;
  std::string secure;
  double startup_timeout_s = 60.0;

  void AddTo(CLI::App* cmd) {
    cmd->add_option("--domain", domain, "DDS domain of the rollout workers")
        ->check(CLI::Range(0, 232))
        ->capture_default_str();
    cmd->add_option(
           "--participant", participant,
           "Fast DDS participant profile file (default: scenarios/qos/participant-loopback.xml)")
        ->check(CLI::ExistingFile);
    process::AddSecureOption(*cmd, &secure);
    cmd->add_option("--startup-timeout", startup_timeout_s,
                    "wall-clock seconds to wait for the other side")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
  }
  RolloutServiceOptions Service() const {
    RolloutServiceOptions o;
    o.domain_id = domain;
    o.profile_files = TrainingProfileFiles(participant);
    o.security_dir = secure;
    o.workers = workers;
    o.startup_timeout_s = startup_timeout_s;
    return o;
  }
};

// What a run changes of its training scenario (wadc launch's train section sets them).
struct TrainingOverrides {
  long iterations = 0;         // 0: the scenario's
  std::string statistics_dir;  // empty: estimated in-process
};

void RunTrain(const std::string& scenario, const std::string& out, bool resume,
              const RolloutOptions& rollouts, const TrainingOverrides& overrides) {
  TrainingScenario s = LoadTrainingScenario(scenario);
  if (overrides.iterations > 0) s.sgdmax.iterations = overrides.iterations;
  s.statistics_dir = overrides.statistics_dir;
  const int free = FreeEntries(CommunicationPattern(LoadCase(s.case_file), s.with_vscs));
  if (s.exact_design) {
    spdlog::info(
        "training {} (L-BFGS with the exact gradient to {} of its start's, {} free entries) into "
        "{}",
        s.design, s.lbfgs.relative_gradient, free, out);
  } else {
    spdlog::info("training {} ({} iterations, M = {}, r = {}, eta = {}, {} free entries) into {}{}",
                 s.design, s.sgdmax.iterations, s.sgdmax.samples, s.sgdmax.radius, s.sgdmax.step,
                 free, out, resume ? " (resuming)" : "");
  }
  if (rollouts.workers > 0) comm::InstallStopHandlers();
  ProgressBar bar;
  const TrainingOutcome o =
      Train(s, out, resume, std::ref(bar),
            rollouts.workers > 0 ? DistributeOverDds(s, rollouts.Service()) : DistributeFn{});
  fmt::print("trained {} in {:.1f} s: K in {}/K.csv (+ K.json), curve in {}/curve.csv\n", s.design,
             o.wall_s, out, out);
  const nlohmann::json meta = nlohmann::json::parse(std::ifstream(out + "/K.json"));
  if (!meta.value("meets_c", true)) {
    spdlog::warn("{}: Rc = {:.4g} on its training statistics is above c = {:.4g}: out of reach",
                 s.design, meta.value("Rc_training_statistics", 0.0), s.tolerance_c);
  }
}

}  // namespace

void ConfigureTrain(CLI::App* cmd) {
  static std::string scenario, out, resume_dir;
  static RolloutOptions rollouts;
  static TrainingOverrides overrides;
  cmd->add_option("scenario", scenario, "training scenario (YAML)");
  cmd->add_option("--iterations", overrides.iterations,
                  "SGDmax iterations (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--statistics", overrides.statistics_dir,
                  "the statistics of xi' from this folder (mean.csv, W.csv, M3.csv, m4.csv) "
                  "instead of estimating them")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", out, "run folder");
  cmd->add_option("--resume", resume_dir, "continue the run in this folder");
  cmd->add_option("--workers", rollouts.workers,
                  "spread each iteration's M rollouts over this many `trainer worker` "
                  "processes over DDS (0: in this process)")
      ->check(CLI::NonNegativeNumber);
  rollouts.AddTo(cmd);
  cmd->callback([cmd] {
    if (!cmd->get_subcommands().empty()) return;  // `trainer worker` runs instead
    if (!resume_dir.empty()) {
      if (!out.empty()) throw InputError("train: give either --out or --resume, not both");
      const std::string saved = (std::filesystem::path(resume_dir) / "scenario.txt").string();
      std::string path = scenario;
      if (path.empty()) std::getline(std::ifstream(saved) >> std::ws, path);
      if (path.empty()) {
        throw InputError(resume_dir + ": not a training run (no scenario.txt); give SCENARIO");
      }
      RunTrain(path, resume_dir, true, rollouts, overrides);
      return;
    }
    if (scenario.empty() || out.empty()) {
      throw InputError("train: give SCENARIO --out RUN, or --resume RUN");
    }
    std::filesystem::create_directories(out);
    WriteFileAtomically((std::filesystem::path(out) / "scenario.txt").string(),
                        std::filesystem::absolute(scenario).string() + "\n");
    RunTrain(scenario, out, false, rollouts, overrides);
  });
}

void ConfigureRolloutWorker(CLI::App* cmd) {
  static std::string scenario, name = "worker-1";
  static RolloutOptions rollouts;
  cmd->add_option("scenario", scenario, "the trainer's training scenario (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--name", name, "this worker's name on the DDS domain")->capture_default_str();
  rollouts.AddTo(cmd);
  cmd->callback([] {
    comm::InstallStopHandlers();
    RunRolloutWorker(LoadTrainingScenario(scenario), name, rollouts.Service());
  });
}

}  // namespace wadc::trainer
