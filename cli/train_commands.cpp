// wadc train | evaluate: SGDmax training of a design (the trainer's command,
// trainer/train_command.hpp) and the costs of any gain.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "core/control/wams_channel.hpp"
#include "core/error.hpp"
#include "core/learning/gain_evaluation.hpp"
#include "trainer/train_command.hpp"

namespace wadc::cli {
namespace {

using nlohmann::json;

void CheckEvaluationSettings(const EvaluationSettings& e) {
  if (!(e.max_delay_s >= 0.0 && e.max_delay_s <= kMaxLinkDelayS)) {
    throw InputError(fmt::format("--delay-max: expected a delay in [0, {:g}] s", kMaxLinkDelayS));
  }
  if (!(e.loss >= 0.0 && e.loss < 1.0)) {
    throw InputError("--loss: expected a probability in [0, 1)");
  }
  if (!(e.c > 0.0)) throw InputError("--c: expected a positive risk tolerance");
  if (e.draws < 2) throw InputError("--draws: expected at least 2 channel draws");
  if (e.kept_per_draw < 1) throw InputError("--kept-per-draw: expected at least 1 step");
}

json EvaluationJson(const std::string& gain_path, const EvaluationSettings& e,
                    const GainEvaluation& v) {
  const bool frozen = !e.statistics_dir.empty();
  json m = json::array();
  for (const Mode& mode : v.modes) {
    m.push_back({{"real", mode.eigenvalue.real()},
                 {"imag", mode.eigenvalue.imag()},
                 {"freq_hz", mode.freq_hz},
                 {"damping", mode.damping}});
  }
  const Eigen::Vector4d& w_share = v.origin.w_share_by_state;
  return {
      {"gain", gain_path},
      {"structured", v.structured},
      {"r", e.r},
      {"R0", v.r0},
      {"Rc", v.rc.mean},
      {"Rc_standard_error", v.rc.standard_error},
      {"statistics", frozen ? "frozen: " + e.statistics_dir : "own (gap pool at this gain)"},
      {"channel_draws", frozen ? 0 : e.draws},
      {"risk_origin",
       {{"m4_share_of_the_first_steps", v.origin.m4_share_early},
        {"first_steps", v.early_steps},
        {"trWQ_share_by_state",
         {{"delta", w_share(0)}, {"omega", w_share(1)}, {"E", w_share(2)}, {"Efd", w_share(3)}}}}},
      {"c", e.c},
      {"L", v.lagrangian.value},
      {"lambda", v.lagrangian.lambda},
      {"R0_through_channel", v.r0_through_channel.mean},
      {"R0_through_channel_standard_error", v.r0_through_channel.standard_error},
      {"state_cost_through_channel", v.state_cost_through_channel.mean},
      {"state_cost_through_channel_standard_error", v.state_cost_through_channel.standard_error},
      {"max_delay_s", e.max_delay_s},
      {"loss", e.loss},
      {"runs", e.runs},
      {"modes_0p1_to_2hz", m}};
}

void PrintEvaluation(const std::string& gain_path, const EvaluationSettings& e,
                     const GainEvaluation& v) {
  fmt::print("{}: {} gain, {} rows\n", gain_path, v.structured ? "WAMS-structured" : "unstructured",
             v.rows);
  fmt::print("  expected over x0 (design model, no delay; R = {} I): R0 = {:.6g}\n", e.r, v.r0);
  fmt::print(
      "  risk with {} (delays U[0, {} s], loss {}): Rc = {:.4g} +- {:.2g} (c = {}) "
      "L = {:.6g} (lambda = {})\n",
      e.statistics_dir.empty()
          ? fmt::format("this gain's own statistics, {} channel draws", e.draws)
          : "frozen statistics from " + e.statistics_dir,
      e.max_delay_s, e.loss, v.rc.mean, v.rc.standard_error, e.c, v.lagrangian.value,
      v.lagrangian.lambda);
  const Eigen::Vector4d& w_share = v.origin.w_share_by_state;
  fmt::print(
      "  where it comes from: {:.0f} % of E[(e'Qe)^2] in the first {} steps after the "
      "impulse; tr(WQ) from the gaps of delta {:.0f} %, omega {:.0f} %, E {:.0f} %, "
      "Efd {:.0f} % (each alone)\n",
      100 * v.origin.m4_share_early, v.early_steps, 100 * w_share(0), 100 * w_share(1),
      100 * w_share(2), 100 * w_share(3));
  fmt::print(
      "  through the channel: R0 = {:.6g} +- {:.2g}, state cost = {:.6g} +- {:.2g} "
      "(mean of {} runs +- standard error)\n",
      v.r0_through_channel.mean, v.r0_through_channel.standard_error,
      v.state_cost_through_channel.mean, v.state_cost_through_channel.standard_error, e.runs);
  fmt::print("  closed-loop modes of A - B K in 0.1-2 Hz:\n");
  for (const Mode& mode : v.modes) {
    fmt::print("    {:9.4f} {:+9.4f}j  {:6.3f} Hz  damping {:6.3f}\n", mode.eigenvalue.real(),
               mode.eigenvalue.imag(), mode.freq_hz, mode.damping);
  }
}

}  // namespace

void AddTrainCommand(CLI::App& app) {
  trainer::ConfigureTrain(
      app.add_subcommand("train", "train a WADC design with SGDmax (paper Algorithm 1)"));
}

void AddEvaluateCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("evaluate", "R0, Rc, L and closed-loop modes of a gain");
  static std::string case_path, gain_path;
  static EvaluationSettings e;
  static bool as_json = false;
  cmd->add_option("case", case_path, "case file (YAML)")->required();
  cmd->add_option("--gain", gain_path, "gain K.csv")->required();
  cmd->add_option("--delay-max", e.max_delay_s, "delays U[0, S] per SG, s (default 0.1)");
  cmd->add_option("--statistics", e.statistics_dir, "the statistics/ folder of a training run");
  cmd->add_option("--loss", e.loss, "packet-loss probability");
  cmd->add_option("--c", e.c, "risk tolerance c of the Lagrangian");
  cmd->add_option("--r", e.r, "R = r I of R0 (the shipped designs' weight by default)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--lambda-max", e.lambda_max, "Lambda of the max-oracle")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--runs", e.runs, "rollouts through sampled channels averaged")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--draws", e.draws, "channel draws of the gain's own statistics (Rc)")
      ->capture_default_str();
  cmd->add_option("--kept-per-draw", e.kept_per_draw,
                  "steps of each draw the importance thinning keeps")
      ->capture_default_str();
  cmd->add_option("--seed", e.seed, "seed of the draws");
  cmd->add_flag("--json", as_json, "print JSON");
  cmd->callback([] {
    CheckEvaluationSettings(e);
    const GainEvaluation v = EvaluateGain(case_path, gain_path, e);
    if (as_json) {
      std::cout << EvaluationJson(gain_path, e, v).dump(2) << '\n';
    } else {
      PrintEvaluation(gain_path, e, v);
    }
  });
}

}  // namespace wadc::cli
