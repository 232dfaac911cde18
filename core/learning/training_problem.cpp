#include "core/learning/training_problem.hpp"

#include <cmath>
#include <random>
#include <sstream>

#include "core/control/structured_gain.hpp"
#include "core/error.hpp"
#include "core/seeding.hpp"

namespace wadc {
namespace {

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

}  // namespace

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

GapPool ScenarioGapPool(const TrainingScenario& s, const LinearizedCase& lc,
                        const Eigen::MatrixXd& k) {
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

PerturbationStatistics StatisticsAt(const TrainingScenario& s, const LinearizedCase& lc,
                                    const GapPool& pool, const Eigen::MatrixXd& k) {
  const int ng = static_cast<int>(lc.grid.generators.size());
  return PerturbationAt(pool, k, lc.linear.b.leftCols(k.rows()), s.q_per_generator.replicate(ng, 1))
      .stats;
}

Eigen::MatrixXd InitialGain(const TrainingScenario& s, const LinearizedCase& lc,
                            const Eigen::MatrixXd& pattern) {
  const Case& c = lc.grid;
  const LinearModel& lin = lc.linear;
  const int ng = static_cast<int>(c.generators.size());
  if (s.initial_gain.empty()) {
    if (s.sgdmax.iterations > 0) {
      throw InputError(s.file +
                       ": initial_gain: missing; K = 0 leaves this system's unstable "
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

Eigen::MatrixXd StatisticsReferenceGain(const TrainingScenario& s, const LinearizedCase& lc) {
  const Eigen::MatrixXd pattern = CommunicationPattern(lc.grid, s.with_vscs);
  return s.statistics_gain.empty() ? InitialGain(s, lc, pattern)
                                   : StatisticsGain(s, lc.grid, pattern);
}

}  // namespace wadc
