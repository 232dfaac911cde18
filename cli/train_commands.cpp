// wadc train | evaluate: SGDmax training of a design (the trainer's command,
// trainer/train_command.hpp) and the costs of any gain.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/seeding.hpp"
#include "core/small_signal.hpp"
#include "core/structured_gain.hpp"
#include "core/training.hpp"
#include "trainer/train_command.hpp"

namespace wadc::cli {
namespace {

using nlohmann::json;

void RunEvaluate(const std::string& case_path, const std::string& gain_path, double max_delay_s,
                 double loss, double c, double lambda_max, int runs, int seed,
                 const std::string& statistics_dir, bool as_json) {
  if (!(max_delay_s >= 0.0 && max_delay_s <= 10.0)) {
    throw InputError("--delay-max: expected a delay in [0, 10] s");
  }
  if (!(loss >= 0.0 && loss < 1.0)) throw InputError("--loss: expected a probability in [0, 1)");
  if (!(c > 0.0)) throw InputError("--c: expected a positive risk tolerance");
  TrainingScenario s;
  s.case_file = case_path;
  s.statistics_max_delay_s = max_delay_s;
  s.statistics_loss = loss;
  s.statistics_runs = runs;
  s.tolerance_c = c;
  const LinearizedCase lc =
      LinearizeCase(LoadCase(case_path), ModelOrder::kFourth, ExciterChoice::kPaper, s.step_s);
  const int ng = static_cast<int>(lc.grid.generators.size());
  const int nv = static_cast<int>(lc.grid.vscs.size());
  const Eigen::MatrixXd k = LoadGain(gain_path, ng, nv);
  const Eigen::MatrixXd pattern = CommunicationPattern(lc.grid, k.rows() > ng);
  const bool structured = !(k.array() != 0.0 && pattern.array() == 0.0).any();
  // The statistics of a training run (so that testing uses the same numbers), or estimated
  // for this gain and channel.
  const PerturbationStatistics stats =
      statistics_dir.empty()
          ? EstimatePerturbation(lc.linear, lc.grid, s, k, static_cast<std::uint64_t>(seed))
          : LoadStatistics(statistics_dir);
  // The design model's costs (no delay) with the risk of the channel's perturbation, and
  // the mean cost of `runs` rollouts through sampled channels.
  s.risk_constrained = true;  // L = R0 + lambda (Rc - c) with the max-oracle's lambda
  s.lambda_max = lambda_max;
  TrainingObjective objective(lc.linear, ng, s, &stats);
  // R0, Rc and L exactly expected over the disturbance distribution (design model, no
  // delay); then the mean of `runs` rollouts through sampled channels.
  const Evaluation expected = objective.EvaluateExpected(k);
  const double r0 = expected.cost.r0(), rc = expected.risk;
  double r0_channel = 0.0, state_channel = 0.0;
  for (int n = 0; n < runs; ++n) {
    const std::uint64_t run_seed = IterationSeed(static_cast<std::uint64_t>(seed), n);
    WamsChannel channel(ControlNodes(lc.grid, k.rows() > ng),
                        SampleChannel(ng, max_delay_s, s.step_s, loss, DeriveSeed(run_seed, 1)),
                        ng);
    const Disturbance d = SampleDisturbances(lc.linear, ng, s, DeriveSeed(run_seed, 2)).front();
    const WindowCost wc = RolloutThroughChannel(objective.spec(), k, d, channel);
    r0_channel += wc.r0() / runs;
    state_channel += wc.state_cost / runs;
  }
  const Lagrangian l = expected.lagrangian;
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
                      {"R0", r0},                  {"Rc", rc},
                      {"c", c},                    {"L", l.value},
                      {"lambda", l.lambda},        {"R0_through_channel", r0_channel},
                      {"state_cost_through_channel", state_channel},
                      {"max_delay_s", max_delay_s}, {"loss", loss},
                      {"runs", runs},              {"modes_0p1_to_2hz", m}}
                     .dump(2)
              << '\n';
    return;
  }
  fmt::print("{}: {} gain, {} rows\n", gain_path, structured ? "WAMS-structured" : "unstructured",
             k.rows());
  fmt::print("  expected over x0 (design model, no delay): R0 = {:.6g}  Rc = {:.6g} (c = {})  "
             "L = {:.6g} (lambda = {})\n",
             r0, rc, c, l.value, l.lambda);
  fmt::print("  through the channel (delays U[0, {} s], loss {}): R0 = {:.6g}, state cost = "
             "{:.6g} (mean of {} runs)\n",
             max_delay_s, loss, r0_channel, state_channel, runs);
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
  static double max_delay_s = 0.1, loss = 0.0, c = 0.5, lambda_max = 10.0;
  static int runs = 20, seed = 1;
  static std::string statistics_dir;
  static bool as_json = false;
  cmd->add_option("case", case_path, "case file (YAML)")->required();
  cmd->add_option("--gain", gain_path, "gain K.csv")->required();
  cmd->add_option("--delay-max", max_delay_s, "delays U[0, S] per SG, s (default 0.1)");
  cmd->add_option("--statistics", statistics_dir, "the statistics/ folder of a training run");
  cmd->add_option("--loss", loss, "packet-loss probability");
  cmd->add_option("--c", c, "risk tolerance c of the Lagrangian");
  cmd->add_option("--lambda-max", lambda_max, "Lambda of the max-oracle")->check(CLI::PositiveNumber);
  cmd->add_option("--runs", runs, "disturbances / channel draws averaged")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", seed, "seed of the draws");
  cmd->add_flag("--json", as_json, "print JSON");
  cmd->callback([] {
    RunEvaluate(case_path, gain_path, max_delay_s, loss, c, lambda_max, runs, seed,
                statistics_dir, as_json);
  });
}

}  // namespace wadc::cli
