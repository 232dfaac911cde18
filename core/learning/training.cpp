#include "core/seeding.hpp"
#include "core/learning/training.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/analysis/lyapunov.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/matrix_io.hpp"
#include "core/control/structured_gain.hpp"
#include "core/io/yaml_node.hpp"
#include "core/parallel.hpp"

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
  root.ExpectOnly({"design", "case", "vscs", "window_s", "step_s", "disturbance", "weights",
                   "risk", "initial_gain", "optimizer", "lbfgs", "sgdmax"});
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
    if (d.Has("impulse_amplitude_pu")) s.impulse_amplitude_pu = d.PositiveNumber("impulse_amplitude_pu");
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
      st.ExpectOnly({"gain", "max_delay_s", "loss", "runs", "kept_per_run", "zopg_samples"});
      if (st.Has("gain")) s.statistics_gain = PathBeside(path, st.String("gain"));
      s.statistics_max_delay_s = st.NonNegativeNumber("max_delay_s", s.statistics_max_delay_s);
      if (s.statistics_max_delay_s > 10.0) st.Fail("max_delay_s", "expected a delay of at most 10 s");
      s.statistics_loss = st.NonNegativeNumber("loss", 0.0);
      if (s.statistics_loss >= 1.0) st.Fail("loss", "expected a probability in [0, 1)");
      s.statistics_runs = st.Integer("runs", s.statistics_runs);
      if (s.statistics_runs < 2) st.Fail("runs", "expected at least 2 channel draws");
      s.statistics_kept_per_run = st.Integer("kept_per_run", s.statistics_kept_per_run);
      if (s.statistics_kept_per_run < 1) st.Fail("kept_per_run", "expected at least 1");
      s.statistics_zopg_samples = st.Integer("zopg_samples", s.statistics_zopg_samples);
      if (s.statistics_zopg_samples < 0) st.Fail("zopg_samples", "expected 0 (all) or more");
    }
  }
  if (root.Has("initial_gain")) s.initial_gain = PathBeside(path, root.String("initial_gain"));
  if (root.Has("sgdmax")) ParseSgdmax(root["sgdmax"], &s);
  const std::string optimizer = root.String("optimizer", "sgdmax");
  if (optimizer != "sgdmax" && optimizer != "lbfgs") root.Fail("optimizer", "expected sgdmax or lbfgs");
  s.exact_design = optimizer == "lbfgs";
  if (root.Has("lbfgs")) {
    const YamlNode l = root["lbfgs"];
    l.ExpectOnly({"relative_gradient", "max_iterations", "refreshes"});
    if (l.Has("relative_gradient")) s.lbfgs.relative_gradient = l.PositiveNumber("relative_gradient");
    s.lbfgs.max_iterations = l.Integer("max_iterations", s.lbfgs.max_iterations);
    if (s.lbfgs.max_iterations < 1) l.Fail("max_iterations", "expected at least 1");
    s.refreshes = l.Integer("refreshes", s.refreshes);
    if (s.refreshes < 1) l.Fail("refreshes", "expected at least 1");
  }
  return s;
}

std::vector<Disturbance> SampleDisturbances(const LinearModel& lin, int num_generators,
                                            const TrainingScenario& s, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int steps = static_cast<int>(std::lround(s.window_s / s.step_s));
  std::vector<Disturbance> out(s.initial_states);
  for (Disturbance& d : out) {
    Eigen::VectorXd w(num_generators);
    for (int g = 0; g < num_generators; ++g) w(g) = s.impulse_amplitude_pu * normal(rng);
    d.x0 = lin.b.leftCols(num_generators) * w;  // x_1 after a one-step impulse at rest
    if (s.noise_std > 0.0) {
      d.noise.resize(lin.a.rows(), steps);
      for (int t = 0; t < steps; ++t) {
        for (int i = 0; i < d.noise.rows(); ++i) d.noise(i, t) = s.noise_std * normal(rng);
      }
    }
  }
  return out;
}

TrainingScenario EvaluationScenario(const std::string& case_file, const EvaluationSettings& e) {
  TrainingScenario s;
  s.case_file = case_file;
  s.statistics_max_delay_s = e.max_delay_s;
  s.statistics_loss = e.loss;
  s.statistics_runs = e.draws;
  s.statistics_kept_per_run = e.kept_per_draw;
  s.r_weight = e.r;
  s.risk_constrained = true;  // L = R0 + lambda (Rc - c) with the max-oracle's lambda
  s.tolerance_c = e.c;
  s.lambda_max = e.lambda_max;
  s.sgdmax.seed = static_cast<std::uint64_t>(e.seed);
  return s;
}

LinearizedCase DesignModel(const TrainingScenario& s) {
  return LinearizeCase(LoadCase(s.case_file), ModelOrder::kFourth, ExciterChoice::kPaper, s.step_s);
}

GapPoolOptions PoolOptions(const TrainingScenario& s) {
  GapPoolOptions o;
  o.max_delay_s = s.statistics_max_delay_s;
  o.loss = s.statistics_loss;
  o.channel_draws = s.statistics_runs;
  o.steps = static_cast<int>(std::lround(s.window_s / s.step_s));
  o.step_s = s.step_s;
  o.amplitude = s.impulse_amplitude_pu;
  o.kept_per_draw = s.statistics_kept_per_run;
  o.threads = s.sgdmax.threads;
  return o;
}

GapPool ScenarioGapPool(const TrainingScenario& s, const LinearizedCase& lc, const Eigen::MatrixXd& k) {
  const int ng = static_cast<int>(lc.grid.generators.size());
  return BuildGapPool(lc.linear.a, lc.linear.b, k, ControlNodes(lc.grid, k.rows() > ng), ng,
                      PoolOptions(s), DeriveSeed(s.sgdmax.seed, kStatisticsSalt));
}

DesignProblem ScenarioProblem(const TrainingScenario& s, const LinearModel& lin, int num_generators,
                              const GapPool* gaps) {
  DesignProblem p;
  p.a = &lin.a;
  p.b = &lin.b;
  p.q = s.q_per_generator.replicate(num_generators, 1);
  p.r = Eigen::VectorXd::Constant(lin.b.cols(), s.r_weight);
  const Eigen::MatrixXd b_v = lin.b.leftCols(num_generators);
  p.sigma0 = s.impulse_amplitude_pu * s.impulse_amplitude_pu * b_v * b_v.transpose();
  p.steps = static_cast<int>(std::lround(s.window_s / s.step_s));
  p.gaps = gaps;
  return p;
}

TrainingObjective::TrainingObjective(const LinearModel& lin, int num_generators,
                                     const TrainingScenario& s,
                                     const PerturbationStatistics* frozen, const GapPool* gaps)
    : lin_(lin), num_generators_(num_generators), scenario_(s),
      statistics_(gaps != nullptr ? nullptr : frozen), gaps_(gaps) {
  spec_.a = &lin_.a;
  spec_.b = &lin_.b;
  spec_.weights.q = s.q_per_generator.replicate(num_generators, 1);
  spec_.weights.r = Eigen::VectorXd::Constant(lin.b.cols(), s.r_weight);
  spec_.steps = static_cast<int>(std::lround(s.window_s / s.step_s));
  const Eigen::MatrixXd b_v = lin.b.leftCols(num_generators);
  sigma0_ = s.impulse_amplitude_pu * s.impulse_amplitude_pu * b_v * b_v.transpose();
  if (statistics_ != nullptr && s.risk_constrained) {  // rollouts carry the risk term only
    risk_form_ = MakeRiskForm(*statistics_);         // where it enters the objective
    spec_.risk = &risk_form_;
  }
}

void TrainingObjective::BeginIteration(std::uint64_t seed, long) {
  disturbances_ = SampleDisturbances(lin_, num_generators_, scenario_, seed);
  if (gaps_ != nullptr && scenario_.risk_constrained) {
    iteration_gaps_ = Subsample(*gaps_, scenario_.statistics_zopg_samples, DeriveSeed(seed, 3));
  }
}

namespace {

WindowCost ExactCost(const LinearModel& lin, const Eigen::MatrixXd& k, const Eigen::MatrixXd& sigma0,
                     const WindowSpec& spec, const PerturbationStatistics* statistics) {
  const ExactWindowCost c =
      ExpectedWindowCost(lin.a, lin.b, k, sigma0, spec.weights.q, spec.weights.r,
                         statistics != nullptr ? &statistics->w : nullptr, spec.steps);
  if (!std::isfinite(c.state_cost + c.input_cost + c.risk_form) ||
      c.state_cost > kDivergenceBound * kDivergenceBound) {
    return {kInfiniteCost, kInfiniteCost, kInfiniteCost, true};
  }
  return {c.state_cost, c.input_cost, c.risk_form, false};
}

}  // namespace

Evaluation TrainingObjective::Complete(const WindowCost& cost, bool with_risk,
                                       double stationary) const {
  Evaluation e;
  e.cost = cost;
  if (gaps_ != nullptr && with_risk) {
    const double t = static_cast<double>(spec_.steps);
    e.risk = cost.diverged ? kInfiniteCost : cost.risk_form + (t - 1.0) / t * stationary;
  } else {
    e.risk = with_risk ? RiskOf(e.cost, *statistics_, spec_.weights.q, spec_.steps) : 0.0;
  }
  e.lagrangian = scenario_.risk_constrained
                     ? MaxOracle(e.cost, e.risk, scenario_.tolerance_c, scenario_.lambda_max)
                     : Lagrangian{e.cost.diverged ? kInfiniteCost : e.cost.r0(), 0.0};
  return e;
}

Evaluation TrainingObjective::EvaluateExpected(const Eigen::MatrixXd& k) const {
  if (gaps_ == nullptr) {
    return Complete(ExactCost(lin_, k, sigma0_, spec_, statistics_), statistics_ != nullptr);
  }
  const DesignCost d =
      ExactDesignCost(ScenarioProblem(scenario_, lin_, num_generators_, gaps_), k, 0.0, false, true);
  WindowCost c{d.state_cost, d.input_cost, d.rc, !d.stable};
  Evaluation e = Complete(c, true);
  e.risk = d.rc;  // the window-exact risk, stationary part included
  if (!scenario_.risk_constrained) e.lagrangian = {d.stable ? d.r0 : kInfiniteCost, 0.0};
  else e.lagrangian = MaxOracle(c, d.rc, scenario_.tolerance_c, scenario_.lambda_max);
  return e;
}

bool TrainingObjective::RiskFollowsGain() const {
  return gaps_ != nullptr && scenario_.risk_constrained;
}

TrainingObjective::GainRisk TrainingObjective::RiskOfGain(const Eigen::MatrixXd& k) const {
  GainRisk r;
  if (!RiskFollowsGain()) return r;
  // With the gap pool the risk term's W is K's own: its factor and stationary part per gain.
  const Eigen::MatrixXd b_k = lin_.b.leftCols(k.rows());
  const GainPerturbation p = PerturbationAt(iteration_gaps_, k, b_k, spec_.weights.q);
  try {
    r.stationary = StationaryRisk(lin_.a - b_k * k, p.stats, spec_.weights.q);
  } catch (const SolverError&) {  // an unstable loop: the perturbation's risk is unbounded
    r.unbounded = true;
    return r;
  }
  // W = B_K cov_y B_K': its factor from cov_y (inputs x inputs) rather than from W itself.
  r.form = rollouts_ == Rollouts::kKernel ? InputRiskForm(b_k, p.cov_y) : MakeRiskForm(p.stats);
  return r;
}

std::vector<WindowCost> TrainingObjective::RollOut(const Eigen::MatrixXd& k,
                                                   const RiskForm* form) const {
  if (rollouts_ == Rollouts::kKernel) {
    std::vector<LoopSample> samples;
    for (const Disturbance& d : disturbances_) samples.push_back({&k, form, &d});
    return RolloutBatch(spec_, samples, 1);
  }
  WindowSpec spec = spec_;
  spec.risk = form;
  std::vector<WindowCost> costs;
  for (const Disturbance& d : disturbances_) {
    costs.push_back(Rollout(spec, k, d));
    if (costs.back().diverged) break;
  }
  return costs;
}

Evaluation TrainingObjective::Evaluate(const Eigen::MatrixXd& k) const {
  if (scenario_.exact_evaluator) return EvaluateExpected(k);
  const GainRisk r = RiskOfGain(k);
  if (r.unbounded) return Complete({kInfiniteCost, kInfiniteCost, kInfiniteCost, true}, true);
  const RiskForm* form = RiskFollowsGain() ? &r.form : spec_.risk;
  WindowCost total;
  const double n = static_cast<double>(disturbances_.size());
  for (const WindowCost& c : RollOut(k, form)) {
    if (c.diverged) return Complete(c, form != nullptr, r.stationary);
    total.state_cost += c.state_cost / n;
    total.input_cost += c.input_cost / n;
    total.risk_form += c.risk_form / n;
  }
  return Complete(total, form != nullptr, r.stationary);
}

bool TrainingObjective::Admissible(const Eigen::MatrixXd& k) const {
  if (!std::isfinite(Evaluate(k).lagrangian.value)) return false;
  if (!scenario_.sgdmax.exact_gradient) return true;
  const Eigen::MatrixXd a_k = lin_.a - lin_.b.leftCols(k.rows()) * k;
  return Eigen::EigenSolver<Eigen::MatrixXd>(a_k, false).eigenvalues().cwiseAbs().maxCoeff() < 1.0;
}

Eigen::MatrixXd TrainingObjective::ExactGradient(const Eigen::MatrixXd& k, double lambda) const {
  if (gaps_ != nullptr) {
    return ExactDesignCost(ScenarioProblem(scenario_, lin_, num_generators_, gaps_), k, lambda, true, false)
        .gradient;
  }
  Eigen::MatrixXd q_lambda = spec_.weights.q.asDiagonal();
  if (statistics_ != nullptr && lambda > 0.0) {
    q_lambda += 4.0 * lambda * spec_.weights.q.asDiagonal() * statistics_->w *
                spec_.weights.q.asDiagonal();
  }
  return ExactPolicyGradient(lin_.a, lin_.b, k, sigma0_, q_lambda, spec_.weights.r, spec_.steps);
}

WindowCost ChannelRollout(const LinearModel& lin, const Case& c, const TrainingScenario& s,
                          const WindowSpec& spec, const Eigen::MatrixXd& k, std::uint64_t run_seed,
                          Eigen::MatrixXd* perturbation) {
  const int ng = static_cast<int>(c.generators.size());
  WamsChannel channel(ControlNodes(c, k.rows() > ng),
                      SampleChannel(ng, s.statistics_max_delay_s, s.step_s, s.statistics_loss,
                                    DeriveSeed(run_seed, 1)),
                      ng);
  const Disturbance d = SampleDisturbances(lin, ng, s, DeriveSeed(run_seed, 2)).front();
  const WindowCost cost = RolloutThroughChannel(spec, k, d, channel, perturbation);
  if (perturbation != nullptr && d.noise.cols() > 0) *perturbation += d.noise;  // xi' = xi + the channel's
  return cost;
}

PerturbationStatistics EstimatePerturbation(const LinearModel& lin, const Case& c,
                                            const TrainingScenario& s, const Eigen::MatrixXd& k,
                                            std::uint64_t seed) {
  const int ng = static_cast<int>(c.generators.size());
  TrainingScenario one = s;
  one.initial_states = 1;
  TrainingObjective objective(lin, ng, one, nullptr);
  const WindowSpec& spec = objective.spec();
  std::vector<Eigen::MatrixXd> runs(s.statistics_runs);
  std::vector<char> diverged(s.statistics_runs, 0);
  // Streams apart from the training iterations' and from each other (channel, disturbance).
  const std::uint64_t statistics_seed = DeriveSeed(seed, kStatisticsSalt);
  ParallelFor(s.statistics_runs, s.sgdmax.threads, [&](int n) {
    const std::uint64_t run_seed = DeriveSeed(statistics_seed, static_cast<std::uint64_t>(n));
    diverged[n] = ChannelRollout(lin, c, one, spec, k, run_seed, &runs[n]).diverged;
  });
  const auto bad = std::find(diverged.begin(), diverged.end(), 1);
  if (bad != diverged.end()) {
    throw SolverError("statistics of xi': the gain diverges through the channel (run " +
                      std::to_string(bad - diverged.begin()) + ", delays up to " +
                      std::to_string(s.statistics_max_delay_s) + " s, loss " +
                      std::to_string(s.statistics_loss) + ")");
  }
  return StatisticsOfRuns(s, ng, runs);
}

Eigen::MatrixXd PerturbationSamples(const LinearModel& lin, const Eigen::MatrixXd& k,
                                    const Eigen::MatrixXd& states, int first) {
  const Eigen::Index n = states.cols() - 1 - first;
  if (n < 1) throw InputError("PerturbationSamples: a trajectory of " + std::to_string(states.cols()) + " steps");
  const Eigen::MatrixXd closed = lin.a - lin.b.leftCols(k.rows()) * k;
  return states.middleCols(first + 1, n) - closed * states.middleCols(first, n);
}

PerturbationStatistics StatisticsOfRuns(const TrainingScenario& s, int num_generators,
                                        const std::vector<Eigen::MatrixXd>& runs) {
  if (runs.empty()) throw InputError("StatisticsOfRuns: no runs to estimate the statistics of xi' from");
  Eigen::Index columns = 0;
  for (const Eigen::MatrixXd& r : runs) columns += r.cols();
  Eigen::MatrixXd samples(runs.front().rows(), columns);
  Eigen::Index c = 0;
  for (const Eigen::MatrixXd& r : runs) {
    samples.middleCols(c, r.cols()) = r;
    c += r.cols();
  }
  return EstimateStatistics(samples, s.q_per_generator.replicate(num_generators, 1));
}

std::string FileFnv1a64(const std::vector<std::string>& paths) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const std::string& path : paths) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot read");
    for (char c; in.get(c);) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  }
  std::ostringstream hex;
  hex << std::hex << h;
  return hex.str();
}

void SaveStatistics(const std::string& dir, const PerturbationStatistics& s) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path d(dir);
  WriteMatrixCsv((d / "mean.csv").string(), s.mean);
  WriteMatrixCsv((d / "W.csv").string(), s.w);
  WriteMatrixCsv((d / "M3.csv").string(), s.m3);
  WriteMatrixCsv((d / "m4.csv").string(), Eigen::MatrixXd::Constant(1, 1, s.m4));
}

PerturbationStatistics LoadStatistics(const std::string& dir) {
  const std::filesystem::path d(dir);
  PerturbationStatistics s;
  s.mean = ReadMatrixCsv((d / "mean.csv").string());
  s.w = ReadMatrixCsv((d / "W.csv").string());
  s.m3 = ReadMatrixCsv((d / "M3.csv").string());
  s.m4 = ReadMatrixCsv((d / "m4.csv").string())(0, 0);
  if (s.w.rows() != s.w.cols() || s.mean.size() != s.w.rows() || s.m3.size() != s.w.rows()) {
    throw InputError(dir + ": statistics of inconsistent sizes");
  }
  return s;
}

}  // namespace wadc

namespace wadc {
namespace {

void WriteJson(const std::filesystem::path& path, const std::string& text) {
  WriteFileAtomically(path.string(), text);
}

Eigen::MatrixXd StatisticsGain(const TrainingScenario& s, const Case& c,
                               const Eigen::MatrixXd& pattern) {
  const Eigen::MatrixXd k = LoadGain(s.statistics_gain, static_cast<int>(c.generators.size()),
                                     static_cast<int>(c.vscs.size()));
  if (k.rows() != pattern.rows()) {
    throw InputError(s.file + ": risk.statistics.gain: " + s.statistics_gain + " has " +
                     std::to_string(k.rows()) + " rows, the design has " +
                     std::to_string(pattern.rows()) + " control inputs");
  }
  return k;
}

// A checkpoint is a gain file of its own plus checkpoint.json naming it, each written
// atomically, the gain first: a run killed at any instant leaves a consistent pair.
void WriteCheckpoint(const std::filesystem::path& dir, long next_iteration,
                     const Eigen::MatrixXd& k) {
  const std::string gain = "checkpoint-" + std::to_string(next_iteration) + ".csv";
  WriteMatrixCsv((dir / gain).string(), k);
  std::string previous;
  if (std::filesystem::exists(dir / "checkpoint.json")) {
    previous = YamlNode::LoadFile((dir / "checkpoint.json").string()).String("gain", "");
  }
  WriteJson(dir / "checkpoint.json",
            "{\"next_iteration\": " + std::to_string(next_iteration) + ", \"gain\": \"" + gain + "\"}\n");
  if (!previous.empty() && previous != gain) std::filesystem::remove(dir / previous);
}

// The curve rows of iterations < `keep` (a resumed run rewrites what came after).
void TruncateCurve(const std::filesystem::path& curve, long keep) {
  std::ifstream in(curve);
  std::vector<std::string> lines;
  const auto fields = [](const std::string& l) { return std::count(l.begin(), l.end(), ','); };
  for (std::string line; std::getline(in, line);) {
    const bool complete = !lines.empty() && fields(line) == fields(lines.front());
    if (lines.empty() || (complete && std::stol(line.substr(0, line.find(','))) < keep)) {
      lines.push_back(line);
    }
  }
  in.close();
  std::string kept;
  for (const std::string& l : lines) kept += l + '\n';
  WriteFileAtomically(curve.string(), kept);  // a kill now must not lose the curve
}

std::string CurveRow(const IterationRecord& r) {
  std::ostringstream row;
  row.precision(10);
  row << r.iteration << ',' << r.at_k.lagrangian.value << ',' << r.at_k.cost.r0() << ','
      << r.at_k.cost.state_cost << ',' << r.at_k.risk << ',' << r.at_k.lagrangian.lambda << ','
      << r.gradient_norm << ',' << r.diverged_samples << ',' << (r.step_rejected ? 1 : 0) << ','
      << r.seconds << ',' << r.expected.lagrangian.value << ',' << r.expected.cost.r0() << ','
      << r.expected.risk;
  return row.str();
}

Eigen::MatrixXd InitialGain(const TrainingScenario& s, const Case& c, const LinearModel& lin,
                            const Eigen::MatrixXd& pattern) {
  const int ng = static_cast<int>(c.generators.size());
  if (s.initial_gain.empty()) {
    if (s.sgdmax.iterations > 0) {
      throw InputError(s.file + ": initial_gain: missing; K = 0 leaves this system's unstable "
                       "open loop, and SGDmax needs a stabilizing structured start");
    }
    return Eigen::MatrixXd::Zero(pattern.rows(), pattern.cols());
  }
  Eigen::MatrixXd k = LoadGain(s.initial_gain, ng, static_cast<int>(c.vscs.size()));
  if (k.rows() != pattern.rows()) {
    throw InputError(s.file + ": initial_gain: " + s.initial_gain + " has " +
                     std::to_string(k.rows()) + " rows, the design has " +
                     std::to_string(pattern.rows()) + " control inputs");
  }
  if ((k.array() != 0.0 && pattern.array() == 0.0).any()) {
    throw InputError(s.file + ": initial_gain: " + s.initial_gain +
                     " has nonzero entries where the WAMS pattern of the case allows none");
  }
  const double radius = Eigen::EigenSolver<Eigen::MatrixXd>(lin.a - lin.b.leftCols(k.rows()) * k)
                            .eigenvalues()
                            .cwiseAbs()
                            .maxCoeff();
  if (radius >= 1.0 && s.sgdmax.iterations > 0) {
    std::ostringstream msg;
    msg << s.file << ": initial_gain: the closed loop A - B K of " << s.initial_gain
        << " is unstable (spectral radius " << radius
        << " >= 1); SGDmax needs a stabilizing structured start";
    throw InputError(msg.str());
  }
  return k;
}

// What K.json says of a design: the scenario, the case's fingerprint and the settings.
nlohmann::json DesignMetadata(const TrainingScenario& s, const Eigen::MatrixXd& pattern, double wall_s,
                              long resumed_from) {
  return {{"design", s.design},
          {"scenario", s.file},
          {"case", s.case_file},
          {"case_fnv1a64", FileFnv1a64({s.case_file})},
          {"risk_constrained", s.risk_constrained},
          {"c", s.tolerance_c},
          {"seed", s.sgdmax.seed},
          {"free_entries", FreeEntries(pattern)},
          {"rows", pattern.rows()},
          {"statistics", {{"max_delay_s", s.statistics_max_delay_s},
                          {"loss", s.statistics_loss},
                          {"channel_draws", s.statistics_runs},
                          {"kept_per_draw", s.statistics_kept_per_run}}},
          {"wall_time_s", wall_s},
          {"resumed_from", resumed_from}};
}

// The converged design: L-BFGS with the exact gradient on the pool of the reference gain; a
// risk design searches its multiplier and rebuilds the pool at the design it found until its
// own Rc meets c and agrees with the one it was trained on (5 %).
TrainingOutcome TrainExact(const TrainingScenario& s, const LinearizedCase& lc,
                           const Eigen::MatrixXd& pattern, const std::filesystem::path& dir,
                           Eigen::MatrixXd k, GapPool gaps, const ProgressFn& progress,
                           std::chrono::steady_clock::time_point t0) {
  const int ng = static_cast<int>(lc.grid.generators.size());
  // Both tables appear whole when the design is done (a killed run has none of its own).
  AtomicFile curve_file((dir / "curve.csv").string());
  std::ostream& curve = curve_file.stream();
  curve << "evaluation,refresh,lambda,L,R0,state_cost,Rc,gradient_norm,seconds\n";
  curve.precision(10);
  AtomicFile refreshes_file((dir / "refreshes.csv").string());
  std::ostream& refreshes = refreshes_file.stream();
  refreshes << "refresh,lambda,R0,Rc_trained,Rc_own,start_gradient_norm,gradient_norm,iterations\n";
  refreshes.precision(10);
  long count = 0;
  int refresh = 0;
  const DesignProgress report = [&](const DesignIterate& it) {
    curve << it.iteration << ',' << refresh << ',' << it.lambda << ',' << it.cost.r0 + it.lambda * it.cost.rc
          << ',' << it.cost.r0 << ',' << it.cost.state_cost << ',' << it.cost.rc << ','
          << it.gradient_norm << ',' << it.seconds << '\n';
    if (progress && it.iteration % 50 == 0) {  // a line per 50 evaluations: their count is not known ahead
      IterationRecord rec;
      rec.iteration = it.iteration;
      rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      rec.at_k.cost = {it.cost.state_cost, it.cost.input_cost, 0.0, false};
      rec.at_k.risk = it.cost.rc;
      rec.at_k.lagrangian = {it.cost.r0 + it.lambda * it.cost.rc, it.lambda};
      rec.gradient_norm = it.gradient_norm;
      progress(rec, 0);
    }
  };
  RiskSearchOptions search;
  search.c = s.tolerance_c;
  nlohmann::json meta_refreshes = nlohmann::json::array();
  MinimizeResult result;
  double lambda = 0.0, rc_own = 0.0;
  // Every solve to the same accuracy: relative to R0's gradient at the design's start K0.
  LbfgsOptions lbfgs = s.lbfgs;
  lbfgs.reference_gradient =
      ExactDesignCost(ScenarioProblem(s, lc.linear, ng, nullptr), k, 0.0, true, false)
          .gradient.cwiseProduct(pattern).norm();
  for (refresh = 0; refresh < s.refreshes; ++refresh) {
    const DesignProblem problem = ScenarioProblem(s, lc.linear, ng, &gaps);
    if (s.risk_constrained) {
      search.lambda_start = lambda;  // a rebuilt pool moves the multiplier, not to 0
      const RiskDesign d = SolveRiskConstrained(problem, k, pattern, search, lbfgs, &count, report);
      result = d.result;
      lambda = d.lambda;
    } else {
      result = MinimizeLagrangian(problem, k, pattern, 0.0, lbfgs, &count, report);
    }
    k = result.k;
    const double rc_trained = ExactDesignCost(problem, k, 0.0, false, true).rc;
    GapPool own = ScenarioGapPool(s, lc, k);
    rc_own = ExactDesignCost(ScenarioProblem(s, lc.linear, ng, &own), k, 0.0, false, true).rc;
    refreshes << refresh << ',' << lambda << ',' << result.cost.r0 << ',' << rc_trained << ',' << rc_own
              << ',' << result.start_gradient_norm << ',' << result.gradient_norm << ','
              << result.iterations << '\n';
    gaps = std::move(own);
    if (!s.risk_constrained) break;
    if (rc_own <= s.tolerance_c && std::abs(rc_own - rc_trained) <= 0.05 * rc_own) break;
  }
  TrainingOutcome out;
  out.k = k;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  curve_file.Commit();
  refreshes_file.Commit();
  WriteMatrixCsv((dir / "K.csv").string(), k);
  SaveStatistics((dir / "statistics").string(),
                 PerturbationAt(gaps, k, lc.linear.b.leftCols(k.rows()),
                                s.q_per_generator.replicate(ng, 1)).stats);
  nlohmann::json meta = DesignMetadata(s, pattern, out.wall_s, 0);
  meta["optimizer"] = "lbfgs";
  meta["relative_gradient"] = s.lbfgs.relative_gradient;
  meta["lambda"] = lambda;
  meta["Rc_own_statistics"] = rc_own;
  meta["refreshes"] = std::min(refresh + 1, s.refreshes);
  meta["evaluations"] = count;
  meta["start_gradient_norm"] = lbfgs.reference_gradient;  // of R0 at K0
  meta["gradient_norm"] = result.gradient_norm;
  WriteJson(dir / "K.json", meta.dump(2) + "\n");
  return out;
}

}  // namespace

Eigen::MatrixXd StatisticsReferenceGain(const TrainingScenario& s, const LinearizedCase& lc) {
  const Eigen::MatrixXd pattern = CommunicationPattern(lc.grid, s.with_vscs);
  return s.statistics_gain.empty() ? InitialGain(s, lc.grid, lc.linear, pattern)
                                   : StatisticsGain(s, lc.grid, pattern);
}

TrainingOutcome Train(const TrainingScenario& s, const std::string& run_dir, bool resume,
                      const ProgressFn& progress, const DistributeFn& distribute) {
  const auto t0 = std::chrono::steady_clock::now();
  const LinearizedCase lc = DesignModel(s);
  const int ng = static_cast<int>(lc.grid.generators.size());
  const Eigen::MatrixXd pattern = CommunicationPattern(lc.grid, s.with_vscs);
  const std::filesystem::path dir(run_dir);
  std::filesystem::create_directories(dir);

  TrainingOutcome out;
  out.k = InitialGain(s, lc.grid, lc.linear, pattern);
  long first = 0;
  const auto checkpoint_json = dir / "checkpoint.json";
  if (resume) {
    if (!std::filesystem::exists(checkpoint_json)) {
      throw InputError(run_dir + ": no checkpoint.json to resume from");
    }
    const YamlNode cp = YamlNode::LoadFile(checkpoint_json.string());  // JSON is YAML
    first = cp.Integer("next_iteration");
    const std::string gain = (dir / cp.String("gain")).string();
    out.k = ReadMatrixCsv(gain);
    if (out.k.rows() != pattern.rows() || out.k.cols() != pattern.cols()) {
      throw InputError(gain + ": gain of the wrong shape for this design");
    }
  }
  out.first_iteration = first;

  // The risk's statistics follow the gain through the gap pool of the reference gain (rebuilt
  // from the scenario on resume: it is deterministic), or are frozen when given.
  std::unique_ptr<PerturbationStatistics> frozen;
  std::unique_ptr<GapPool> gaps;
  if (!s.statistics_dir.empty()) {
    frozen = std::make_unique<PerturbationStatistics>(LoadStatistics(s.statistics_dir));
    SaveStatistics((dir / "statistics").string(), *frozen);
  } else {
    const Eigen::MatrixXd k_ref = StatisticsReferenceGain(s, lc);
    if (!k_ref.isZero()) gaps = std::make_unique<GapPool>(ScenarioGapPool(s, lc, k_ref));
  }
  if (s.exact_design) {
    if (resume) throw InputError(s.file + ": optimizer: lbfgs keeps no checkpoints (a design takes a minute or two); train it again");
    if (!gaps) throw InputError(s.file + ": optimizer: lbfgs needs the statistics to follow the gain (no --statistics)");
    return TrainExact(s, lc, pattern, dir, out.k, std::move(*gaps), progress, t0);
  }
  TrainingObjective local(lc.linear, ng, s, frozen.get(), gaps.get());
  // Workers rebuild the pool from the scenario; empty statistics say so.
  const std::unique_ptr<Objective> distributed =
      distribute ? distribute(local, frozen ? *frozen : PerturbationStatistics{}) : nullptr;
  Objective& objective = distributed ? *distributed : local;

  const auto curve_path = dir / "curve.csv";
  if (resume) {
    TruncateCurve(curve_path, first);
  } else {
    // Then appended row by row on purpose: a resumed run keeps the rows before its
    // checkpoint (TruncateCurve drops a row a kill tore).
    WriteFileAtomically(curve_path.string(),
        "iteration,L,R0,state_cost,Rc,lambda,gradient_norm,diverged_samples,step_rejected,"
           "seconds,L_expected,R0_expected,Rc_expected\n");
  }
  std::ofstream curve(curve_path, std::ios::app);
  for (long j = first; j < s.sgdmax.iterations; ++j) {
    IterationRecord rec = SgdmaxIteration(objective, out.k, pattern, s.sgdmax, j);
    curve << CurveRow(rec) << '\n';
    out.curve.push_back(rec);
    if (progress) progress(rec, s.sgdmax.iterations);
    if ((j + 1) % s.checkpoint_every == 0 || j + 1 == s.sgdmax.iterations) {
      curve.flush();
      WriteCheckpoint(dir, j + 1, out.k);
    }
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WriteMatrixCsv((dir / "K.csv").string(), out.k);
  nlohmann::json meta = DesignMetadata(s, pattern, out.wall_s, first);
  meta["optimizer"] = "sgdmax";
  meta["lambda_max"] = s.lambda_max;
  meta["iterations"] = s.sgdmax.iterations;
  meta["samples"] = s.sgdmax.samples;
  meta["radius"] = s.sgdmax.radius;
  meta["step"] = s.sgdmax.step;
  meta["estimator"] = s.sgdmax.baseline ? "baseline" : "one_point";
  WriteJson(dir / "K.json", meta.dump(2) + "\n");
  return out;
}

}  // namespace wadc
