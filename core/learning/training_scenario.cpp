#include "core/learning/training_scenario.hpp"

#include <fmt/format.h>

#include "core/control/wams_channel.hpp"
#include "core/io/yaml_node.hpp"

namespace wadc {
namespace {

void ParseSgdmax(const YamlNode& n, TrainingScenario* s) {
  n.ExpectOnly({"radius", "samples", "step", "iterations", "estimator", "gradient", "evaluator",
                "seed", "threads", "checkpoint_every"});
  SgdmaxOptions& o = s->sgdmax;
  o.radius = n.Has("radius") ? n.PositiveNumber("radius") : o.radius;
  o.samples = n.Integer("samples", o.samples);
  if (o.samples < 1) n.Fail("samples", "expected at least 1");
  o.step = n.Has("step") ? n.PositiveNumber("step") : o.step;
  o.iterations = n.Integer("iterations", static_cast<int>(o.iterations));
  if (o.iterations < 0) n.Fail("iterations", "expected a number >= 0");
  const std::string estimator = n.String("estimator", "baseline");
  if (estimator != "baseline" && estimator != "one_point") {
    n.Fail("estimator", "expected baseline or one_point");
  }
  o.baseline = estimator == "baseline";
  const int seed = n.Integer("seed", 1);
  if (seed < 0) n.Fail("seed", "expected a non-negative integer");
  o.seed = static_cast<std::uint64_t>(seed);
  const std::string gradient = n.String("gradient", "zopg");
  if (gradient != "zopg" && gradient != "exact") n.Fail("gradient", "expected zopg or exact");
  o.exact_gradient = gradient == "exact";
  const std::string evaluator = n.String("evaluator", "rollout");
  if (evaluator != "rollout" && evaluator != "lyapunov") {
    n.Fail("evaluator", "expected rollout or lyapunov");
  }
  s->exact_evaluator = evaluator == "lyapunov";
  o.threads = n.Integer("threads", 0);
  if (o.threads < 0) n.Fail("threads", "expected 0 (all cores) or more");
  s->checkpoint_every = n.Integer("checkpoint_every", 100);
  if (s->checkpoint_every < 1) n.Fail("checkpoint_every", "expected at least 1");
}

}  // namespace

TrainingScenario LoadTrainingScenario(const std::string& path) {
  const YamlNode root = YamlNode::LoadFile(path);
  root.ExpectOnly({"design", "case", "vscs", "window_s", "step_s", "disturbance", "weights", "risk",
                   "initial_gain", "optimizer", "lbfgs", "sgdmax"});
  TrainingScenario s;
  s.file = path;
  s.design = root.String("design");
  s.case_file = PathBeside(path, root.String("case"));
  s.with_vscs = root.Bool("vscs", true);
  s.window_s = root.Has("window_s") ? root.PositiveNumber("window_s") : s.window_s;
  s.step_s = root.Has("step_s") ? root.PositiveNumber("step_s") : s.step_s;
  const double steps = s.window_s / s.step_s;
  if (steps < 1.0 || steps > 1e7) root.Fail("window_s", "expected 1 to 1e7 steps of step_s");
  if (root.Has("disturbance")) {
    const YamlNode d = root["disturbance"];
    d.ExpectOnly({"impulse_amplitude_pu", "initial_states", "noise_std"});
    if (d.Has("impulse_amplitude_pu")) {
      s.impulse_amplitude_pu = d.PositiveNumber("impulse_amplitude_pu");
    }
    s.initial_states = d.Integer("initial_states", s.initial_states);
    if (s.initial_states < 1) d.Fail("initial_states", "expected at least 1");
    s.noise_std = d.NonNegativeNumber("noise_std", 0.0);
  }
  if (root.Has("weights")) {
    const YamlNode w = root["weights"];
    w.ExpectOnly({"q", "r"});
    if (w.Has("q")) {
      const auto q = w.Sequence("q");
      if (q.size() != 4) w.Fail("q", "expected 4 weights: delta, omega, E, Efd");
      for (int k = 0; k < 4; ++k) {
        s.q_per_generator(k) = q[k].Number();
        if (s.q_per_generator(k) < 0.0) q[k].Fail("expected a weight >= 0");
      }
    }
    if (w.Has("r")) s.r_weight = w.PositiveNumber("r");
  }
  if (root.Has("risk")) {
    const YamlNode r = root["risk"];
    r.ExpectOnly({"c", "lambda_max", "statistics"});
    s.risk_constrained = true;
    s.tolerance_c = r.PositiveNumber("c");
    s.lambda_max = r.PositiveNumber("lambda_max");
    if (r.Has("statistics")) {
      const YamlNode st = r["statistics"];
      st.ExpectOnly(
          {"gain", "max_delay_s", "loss", "runs", "kept_per_run", "zopg_samples", "offline"});
      if (st.Has("gain")) s.statistics_gain = PathBeside(path, st.String("gain"));
      s.statistics_max_delay_s = st.NonNegativeNumber("max_delay_s", s.statistics_max_delay_s);
      if (s.statistics_max_delay_s > kMaxLinkDelayS) {
        st.Fail("max_delay_s", fmt::format("expected a delay of at most {:g} s", kMaxLinkDelayS));
      }
      s.statistics_loss = st.NonNegativeNumber("loss", 0.0);
      if (s.statistics_loss >= 1.0) st.Fail("loss", "expected a probability in [0, 1)");
      s.statistics_runs = st.Integer("runs", s.statistics_runs);
      if (s.statistics_runs < 2) st.Fail("runs", "expected at least 2 channel draws");
      s.statistics_kept_per_run = st.Integer("kept_per_run", s.statistics_kept_per_run);
      if (s.statistics_kept_per_run < 1) st.Fail("kept_per_run", "expected at least 1");
      s.statistics_zopg_samples = st.Integer("zopg_samples", s.statistics_zopg_samples);
      if (s.statistics_zopg_samples < 0) st.Fail("zopg_samples", "expected 0 (all) or more");
      s.statistics_offline = st.Bool("offline", false);
    }
  }
  if (root.Has("initial_gain")) s.initial_gain = PathBeside(path, root.String("initial_gain"));
  if (root.Has("sgdmax")) ParseSgdmax(root["sgdmax"], &s);
  const std::string optimizer = root.String("optimizer", "sgdmax");
  if (optimizer != "sgdmax" && optimizer != "lbfgs") {
    root.Fail("optimizer", "expected sgdmax or lbfgs");
  }
  s.exact_design = optimizer == "lbfgs";
  if (root.Has("lbfgs")) {
    const YamlNode l = root["lbfgs"];
    l.ExpectOnly({"relative_gradient", "max_iterations", "refreshes"});
    if (l.Has("relative_gradient")) {
      s.lbfgs.relative_gradient = l.PositiveNumber("relative_gradient");
    }
    s.lbfgs.max_iterations = l.Integer("max_iterations", s.lbfgs.max_iterations);
    if (s.lbfgs.max_iterations < 1) l.Fail("max_iterations", "expected at least 1");
    s.refreshes = l.Integer("refreshes", s.refreshes);
    if (s.refreshes < 1) l.Fail("refreshes", "expected at least 1");
  }
  return s;
}

}  // namespace wadc
