// wadc train | evaluate: SGDmax training of a design (the trainer's command,
// trainer/train_command.hpp) and the costs of any gain.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/learning/exact_design.hpp"
#include "core/seeding.hpp"
#include "core/analysis/small_signal.hpp"
#include "core/control/structured_gain.hpp"
#include "core/learning/training.hpp"
#include "core/parallel.hpp"
#include "trainer/train_command.hpp"

namespace wadc::cli {
namespace {

using nlohmann::json;

void RunEvaluate(const std::string& case_path, const std::string& gain_path, const EvaluationSettings& e,
                 int runs, const std::string& statistics_dir, bool as_json) {
  if (!(e.max_delay_s >= 0.0 && e.max_delay_s <= 10.0)) {
    throw InputError("--delay-max: expected a delay in [0, 10] s");
  }
  if (!(e.loss >= 0.0 && e.loss < 1.0)) throw InputError("--loss: expected a probability in [0, 1)");
  if (!(e.c > 0.0)) throw InputError("--c: expected a positive risk tolerance");
  if (e.draws < 2) throw InputError("--draws: expected at least 2 channel draws");
  if (e.kept_per_draw < 1) throw InputError("--kept-per-draw: expected at least 1 step");
  const TrainingScenario s = EvaluationScenario(case_path, e);
  const LinearizedCase lc =
      DesignModel(s);
  const int ng = static_cast<int>(lc.grid.generators.size());
  const int nv = static_cast<int>(lc.grid.vscs.size());
  const Eigen::MatrixXd k = LoadGain(gain_path, ng, nv);
  const Eigen::MatrixXd pattern = CommunicationPattern(lc.grid, k.rows() > ng);
  const bool structured = !(k.array() != 0.0 && pattern.array() == 0.0).any();
  // The gain's own statistics: the gaps of its closed loop through sampled channels (the
  // pool a training with the same seed builds), or frozen ones from a training run.
  const bool frozen = !statistics_dir.empty();
  const PerturbationStatistics frozen_stats = frozen ? LoadStatistics(statistics_dir) : PerturbationStatistics{};
  const GapPool pool = frozen || k.isZero() ? GapPool{} : ScenarioGapPool(s, lc, k);
  TrainingObjective objective(lc.linear, ng, s, frozen ? &frozen_stats : nullptr,
                              frozen || k.isZero() ? nullptr : &pool);
  const Evaluation expected = objective.EvaluateExpected(k);
  const double r0 = expected.cost.r0();
  const Estimate rc = frozen || k.isZero()
                          ? Estimate{expected.risk, 0.0}
                          : RiskWithError(ScenarioProblem(s, lc.linear, ng, nullptr), pool, k);
  // The mean costs of `runs` rollouts through sampled channels, each its own disturbance.
  std::vector<double> r0_runs(runs), state_runs(runs);
  ParallelFor(runs, 0, [&](int n) {
    const std::uint64_t run_seed = IterationSeed(static_cast<std::uint64_t>(e.seed), n);
    const WindowCost wc = ChannelRollout(lc.linear, lc.grid, s, objective.spec(), k, run_seed);
    r0_runs[n] = wc.r0();
    state_runs[n] = wc.state_cost;
  });
  const Estimate r0_channel = MeanOf(r0_runs), state_channel = MeanOf(state_runs);
  const int early_steps = static_cast<int>(std::lround(e.max_delay_s / s.step_s)) + 1;
  const RiskOrigin origin = frozen || k.isZero()
                                ? RiskOrigin{}
                                : OriginOfRisk(pool, k, lc.linear.b.leftCols(k.rows()),
                                               s.q_per_generator.replicate(ng, 1), early_steps);
  const Lagrangian l = MaxOracle(expected.cost, rc.mean, e.c, e.lambda_max);
  const ClosedLoop closed = CloseLoop(lc.linear, k, Eigen::MatrixXd::Identity(4 * ng, 4 * ng));
  const std::vector<Mode> modes =
      ModesInBand(AnalyzeDiscreteModes(closed.a, lc.linear.dt_s, *lc.model), 0.1, 2.0);
  if (as_json) {
    json m = json::array();
    for (const Mode& mode : modes) {
      m.push_back({{"real", mode.eigenvalue.real()}, {"imag", mode.eigenvalue.imag()},
                   {"freq_hz", mode.freq_hz}, {"damping", mode.damping}});
    }
    std::cout << json{{"gain", gain_path},         {"structured", structured},
                      {"r", e.r},
                      {"R0", r0},                  {"Rc", rc.mean},
                      {"Rc_standard_error", rc.standard_error},
                      {"statistics", frozen ? "frozen: " + statistics_dir : "own (gap pool at this gain)"},
                      {"channel_draws", frozen ? 0 : e.draws},
                      {"risk_origin",
                       {{"m4_share_of_the_first_steps", origin.m4_share_early},
                        {"first_steps", early_steps},
                        {"trWQ_share_by_state",
                         {{"delta", origin.w_share_by_state(0)}, {"omega", origin.w_share_by_state(1)},
                          {"E", origin.w_share_by_state(2)}, {"Efd", origin.w_share_by_state(3)}}}}},
                      {"c", e.c},                  {"L", l.value},
                      {"lambda", l.lambda},        {"R0_through_channel", r0_channel.mean},
                      {"R0_through_channel_standard_error", r0_channel.standard_error},
                      {"state_cost_through_channel", state_channel.mean},
                      {"state_cost_through_channel_standard_error", state_channel.standard_error},
                      {"max_delay_s", e.max_delay_s}, {"loss", e.loss},
                      {"runs", runs},              {"modes_0p1_to_2hz", m}}
                     .dump(2)
              << '\n';
    return;
  }
  fmt::print("{}: {} gain, {} rows\n", gain_path, structured ? "WAMS-structured" : "unstructured",
             k.rows());
  fmt::print("  expected over x0 (design model, no delay; R = {} I): R0 = {:.6g}\n", e.r, r0);
  fmt::print("  risk with {} (delays U[0, {} s], loss {}): Rc = {:.4g} +- {:.2g} (c = {}) "
             "L = {:.6g} (lambda = {})\n",
             frozen ? "frozen statistics from " + statistics_dir
                    : fmt::format("this gain's own statistics, {} channel draws", e.draws),
             e.max_delay_s, e.loss, rc.mean, rc.standard_error, e.c, l.value, l.lambda);
  fmt::print("  where it comes from: {:.0f} % of E[(e'Qe)^2] in the first {} steps after the "
             "impulse; tr(WQ) from the gaps of delta {:.0f} %, omega {:.0f} %, E {:.0f} %, Efd {:.0f} % "
             "(each alone)\n",
             100 * origin.m4_share_early, early_steps, 100 * origin.w_share_by_state(0),
             100 * origin.w_share_by_state(1), 100 * origin.w_share_by_state(2),
             100 * origin.w_share_by_state(3));
  fmt::print("  through the channel: R0 = {:.6g} +- {:.2g}, state cost = {:.6g} +- {:.2g} "
             "(mean of {} runs +- standard error)\n",
             r0_channel.mean, r0_channel.standard_error, state_channel.mean,
             state_channel.standard_error, runs);
  fmt::print("  closed-loop modes of A - B K in 0.1-2 Hz:\n");
  for (const Mode& mode : modes) {
    fmt::print("    {:9.4f} {:+9.4f}j  {:6.3f} Hz  damping {:6.3f}\n", mode.eigenvalue.real(),
               mode.eigenvalue.imag(), mode.freq_hz, mode.damping);
  }
}

}  // namespace

void AddTrainCommand(CLI::App& app) {
  trainer::ConfigureTrain(app.add_subcommand("train", "train a WADC design with SGDmax (paper Algorithm 1)"));
}

void AddEvaluateCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("evaluate", "R0, Rc, L and closed-loop modes of a gain");
  static std::string case_path, gain_path;
  static EvaluationSettings e;
  static int runs = 100;
  static std::string statistics_dir;
  static bool as_json = false;
  cmd->add_option("case", case_path, "case file (YAML)")->required();
  cmd->add_option("--gain", gain_path, "gain K.csv")->required();
  cmd->add_option("--delay-max", e.max_delay_s, "delays U[0, S] per SG, s (default 0.1)");
  cmd->add_option("--statistics", statistics_dir, "the statistics/ folder of a training run");
  cmd->add_option("--loss", e.loss, "packet-loss probability");
  cmd->add_option("--c", e.c, "risk tolerance c of the Lagrangian");
  cmd->add_option("--r", e.r, "R = r I of R0 (the shipped designs' weight by default)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--lambda-max", e.lambda_max, "Lambda of the max-oracle")->check(CLI::PositiveNumber);
  cmd->add_option("--runs", runs, "rollouts through sampled channels averaged")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--draws", e.draws, "channel draws of the gain's own statistics (Rc)")
      ->capture_default_str();
  cmd->add_option("--kept-per-draw", e.kept_per_draw, "steps of each draw the importance thinning keeps")
      ->capture_default_str();
  cmd->add_option("--seed", e.seed, "seed of the draws");
  cmd->add_flag("--json", as_json, "print JSON");
  cmd->callback([] {
    RunEvaluate(case_path, gain_path, e, runs, statistics_dir, as_json);
  });
}

}  // namespace wadc::cli
