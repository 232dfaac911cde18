#include "core/learning/gap_statistics.hpp"

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/learning/sgdmax.hpp"
#include "core/models/machine_model.hpp"
#include "core/parallel.hpp"
#include "core/seeding.hpp"

namespace wadc {
namespace {

// Without losses the channel is a delay line per SG: every node holds x_i(t - d_i) of a
// remote SG i (the operating point before its first sample arrives) and its own SG's current
// state, so the held states need no per-node channel: X~ by blocks from a ring of past
// states, D = X~ - X, and u_l = -K_l x~(l) = -K_l X~ + (K_l o own_l) D. The result is the
// channel's (tests/design_test.cpp builds both) at a small part of its cost.
class DelayLine {
 public:
  DelayLine(const ChannelModel& model, const Eigen::MatrixXd& x0)
      : delay_(model.delay_steps), past_(model.max_delay_steps() + 1, x0) {}

  // Stores X_t and returns X~_t.
  const Eigen::MatrixXd& Publish(long t, const Eigen::MatrixXd& x) {
    const int depth = static_cast<int>(past_.size());
    past_[t % depth] = x;
    held_.setZero(x.rows(), x.cols());
    for (int i = 0; i < static_cast<int>(delay_.size()); ++i) {
      const long sent = t - delay_[i];
      if (sent < 0) continue;
      held_.middleRows(kWadcStatesPerGenerator * i, kWadcStatesPerGenerator) =
          past_[sent % depth].middleRows(kWadcStatesPerGenerator * i, kWadcStatesPerGenerator);
    }
    return held_;
  }

 private:
  std::vector<int> delay_;
  std::vector<Eigen::MatrixXd> past_;
  Eigen::MatrixXd held_;
};

void CheckBounded(const Eigen::MatrixXd& x, int t) {
  if (!(x.cwiseAbs().maxCoeff() <= kDivergenceBound)) {
    throw SolverError(
        "gap statistics: the reference gain diverges through a sampled channel "
        "(delays up to the bound; step " +
        std::to_string(t) + ")");
  }
}

// Runs the 16 unit-impulse rollouts of one channel draw in lockstep and hands `visit` the gap
// sample D_t of every step t (states x 16, or nodes*states x 16 per node).
template <typename Visit>
void RolloutGaps(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& k,
                 const std::vector<ControlNode>& nodes, int num_generators,
                 const ChannelModel& model, bool per_node, int steps, Visit&& visit) {
  const int n = static_cast<int>(a.rows());
  const int nodes_n = static_cast<int>(nodes.size());
  const Eigen::MatrixXd b_k = b.leftCols(k.rows());
  Eigen::MatrixXd x = b.leftCols(num_generators);  // x0 of impulse g: column g of B_V
  if (!per_node) {
    DelayLine line(model, Eigen::MatrixXd::Zero(n, num_generators));
    const Eigen::MatrixXd k_own = k - k.cwiseProduct(RemoteStateMask(nodes, n));
    for (int t = 0; t < steps; ++t) {
      const Eigen::MatrixXd& held = line.Publish(t, x);
      const Eigen::MatrixXd d = held - x;
      visit(t, d);
      x = a * x + b_k * (k_own * d - k * held);
      CheckBounded(x, t);
    }
    return;
  }
  std::vector<WamsChannel> channels(num_generators, WamsChannel(nodes, model, num_generators));
  Eigen::MatrixXd d(nodes_n * n, num_generators);
  for (int t = 0; t < steps; ++t) {
    for (int g = 0; g < num_generators; ++g) {
      channels[g].Publish(x.col(g));
      for (int l = 0; l < nodes_n; ++l)
        d.block(l * n, g, n, 1) = channels[g].Received(l) - x.col(g);
    }
    visit(t, d);
    Eigen::MatrixXd u(k.rows(), num_generators);
    for (int g = 0; g < num_generators; ++g) u.col(g) = StructuredControl(k, channels[g]);
    x = a * x + b_k * u;
    CheckBounded(x, t);
  }
}

// tau with sum_t min(1, n_t / tau) = kept (bisection in log tau).
double ThinningThreshold(const std::vector<double>& norms, double kept) {
  double lo = 1e-300, hi = 0.0;
  for (double v : norms) hi += v;
  if (hi <= 0.0 || kept >= static_cast<double>(norms.size())) return 0.0;
  for (int it = 0; it < 200; ++it) {
    const double tau = std::sqrt(lo * hi);
    double expected = 0.0;
    for (double v : norms) expected += std::min(1.0, v / tau);
    (expected > kept ? lo : hi) = tau;
  }
  return hi;
}

}  // namespace

constexpr int kMaxJackknifeGroups = 16;
// A draw's gaps at every step are kept in memory up to this size (16 MB for this grid without
// losses; the per-node gaps of a lossy channel are 19 times that and are rolled out twice).
constexpr double kGapReplayBytes = 64e6;

GapPool BuildGapPool(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                     const Eigen::MatrixXd& k_ref, const std::vector<ControlNode>& nodes,
                     int num_generators, const GapPoolOptions& o, std::uint64_t seed) {
  GapPool pool;
  pool.num_states = static_cast<int>(a.rows());
  pool.num_nodes = static_cast<int>(nodes.size());
  pool.per_node = o.loss > 0.0;
  pool.amplitude = o.amplitude;
  pool.factors = num_generators;
  pool.own_mask = RemoteStateMask(nodes, pool.num_states);
  const int rows = pool.per_node ? pool.num_nodes * pool.num_states : pool.num_states;
  std::vector<std::vector<Eigen::MatrixXd>> kept(o.channel_draws);
  std::vector<std::vector<double>> keep_probabilities(o.channel_draws);
  std::vector<Eigen::MatrixXd> draw_covariance(o.channel_draws);
  std::vector<std::vector<int>> kept_steps(o.channel_draws);
  ParallelFor(o.channel_draws, o.threads, [&](int c) {
    const std::uint64_t draw_seed = DeriveSeed(seed, static_cast<std::uint64_t>(c));
    const ChannelModel model =
        SampleChannel(num_generators, o.max_delay_s, o.step_s, o.loss, DeriveSeed(draw_seed, 1));
    std::vector<double> norms(o.steps);
    draw_covariance[c] = Eigen::MatrixXd::Zero(rows, rows);
    // The draw's gaps are kept for the thinning when they fit the budget, else rolled out again.
    const bool replay =
        static_cast<double>(rows) * num_generators * o.steps * sizeof(double) > kGapReplayBytes;
    Eigen::MatrixXd every_step(rows,
                               replay ? 0 : static_cast<Eigen::Index>(num_generators) * o.steps);
    RolloutGaps(a, b, k_ref, nodes, num_generators, model, pool.per_node, o.steps,
                [&](int t, const Eigen::MatrixXd& d) {
                  norms[t] = d.squaredNorm() * d.squaredNorm();
                  draw_covariance[c].noalias() += d * d.transpose();
                  if (!replay)
                    every_step.middleCols(static_cast<Eigen::Index>(t) * num_generators,
                                          num_generators) = d;
                });
    const double tau = ThinningThreshold(norms, o.kept_per_draw);
    std::mt19937_64 rng(DeriveSeed(draw_seed, 2));
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    std::vector<double> keep_probability(o.steps);
    for (int t = 0; t < o.steps; ++t) {
      keep_probability[t] = tau > 0.0 ? std::min(1.0, norms[t] / tau) : 1.0;
      if (uniform(rng) >= keep_probability[t]) keep_probability[t] = 0.0;
    }
    const auto keep = [&](int t, const Eigen::Ref<const Eigen::MatrixXd>& d) {
      if (keep_probability[t] <= 0.0) return;
      kept[c].emplace_back(d);
      keep_probabilities[c].push_back(keep_probability[t]);
      kept_steps[c].push_back(t);
    };
    if (replay) {
      RolloutGaps(a, b, k_ref, nodes, num_generators, model, pool.per_node, o.steps, keep);
    } else {
      for (int t = 0; t < o.steps; ++t) {
        keep(t,
             every_step.middleCols(static_cast<Eigen::Index>(t) * num_generators, num_generators));
      }
    }
  });
  const int groups = std::min(o.channel_draws, kMaxJackknifeGroups);
  pool.group_covariance.assign(groups, Eigen::MatrixXd::Zero(rows, rows));
  pool.group_steps.assign(groups, 0);
  long count = 0;
  for (int c = 0; c < o.channel_draws; ++c) count += static_cast<long>(kept[c].size());
  pool.gaps.resize(rows, count * num_generators);
  const double all_steps = static_cast<double>(o.channel_draws) * o.steps;
  for (int c = 0; c < o.channel_draws; ++c) {
    pool.group_covariance[c % groups] += draw_covariance[c];
    pool.group_steps[c % groups] += o.steps;
    for (std::size_t s = 0; s < kept[c].size(); ++s) {
      pool.gaps.middleCols(static_cast<Eigen::Index>(pool.weight.size()) * num_generators,
                           num_generators) = kept[c][s];
      pool.weight.push_back(1.0 / (keep_probabilities[c][s] * all_steps));
      pool.group.push_back(c % groups);
      pool.step.push_back(kept_steps[c][s]);
    }
  }
  pool.covariance = Eigen::MatrixXd::Zero(rows, rows);
  for (const Eigen::MatrixXd& g : pool.group_covariance) pool.covariance += g;
  pool.covariance /= all_steps;
  pool.raw_samples = static_cast<long>(all_steps);
  return pool;
}

namespace {

// The fourth moment's samples are taken in fixed chunks, each chunk's sums kept apart and
// added in order: the result is the same bits on any number of threads, and a chunk's
// products (inputs x chunk columns) stay small enough to be reused, not mapped afresh.
constexpr int kSamplesPerChunk = 32;

int Chunks(const GapPool& pool) {
  return (pool.samples() + kSamplesPerChunk - 1) / kSamplesPerChunk;
}

// Threads pay for themselves only on a pool of this grid's size (a thread's start costs about
// as much as 1e5 multiply-adds): a small pool is summed on the calling thread.
int ThreadsFor(const GapPool& pool, const Eigen::MatrixXd& k, int threads) {
  const double work = static_cast<double>(pool.gaps.size()) * static_cast<double>(k.rows());
  return work < 1e7 ? 1 : threads;
}

// The columns of chunk c's samples in `gaps`.
std::pair<Eigen::Index, Eigen::Index> ChunkColumns(const GapPool& pool, int c) {
  const int first = c * kSamplesPerChunk,
            count = std::min(kSamplesPerChunk, pool.samples() - first);
  return {static_cast<Eigen::Index>(first) * pool.factors,
          static_cast<Eigen::Index>(count) * pool.factors};
}

// Kb M for M with the pool's stacked rows (its gaps' columns or its covariance), Kb the gain
// that meets the gaps: K with each node's own SG masked (`Masked`), or, with the gaps stacked
// per node, row l of K against node l's block only (the block-diagonal product done block by
// block, not through the zeros).
Eigen::MatrixXd BlockRowsTimes(const GapPool& pool, const Eigen::MatrixXd& kb,
                               const Eigen::Ref<const Eigen::MatrixXd>& m) {
  if (!pool.per_node) return kb * m;
  const int n = pool.num_states;
  Eigen::MatrixXd y(kb.rows(), m.cols());
  for (int l = 0; l < kb.rows(); ++l) {
    y.row(l).noalias() = kb.row(l) * m.middleRows(static_cast<Eigen::Index>(l) * n, n);
  }
  return y;
}

// d/dK of tr(Ybar' Kb D) over the columns given: Ybar D' where Kb has free entries.
Eigen::MatrixXd BlockRowsGradient(const GapPool& pool, const Eigen::MatrixXd& y_bar,
                                  Eigen::Index first_col, Eigen::Index cols) {
  if (!pool.per_node)
    return (y_bar * pool.gaps.middleCols(first_col, cols).transpose()).cwiseProduct(pool.own_mask);
  const int n = pool.num_states;
  Eigen::MatrixXd g(pool.num_nodes, n);
  for (int l = 0; l < pool.num_nodes; ++l) {
    g.row(l).noalias() =
        y_bar.row(l) *
        pool.gaps.block(static_cast<Eigen::Index>(l) * n, first_col, n, cols).transpose();
  }
  return g;
}

// (Kb C) Kb' from Kb C.
Eigen::MatrixXd TimesBlockRowsTransposed(const GapPool& pool, const Eigen::MatrixXd& kc,
                                         const Eigen::MatrixXd& kb) {
  if (!pool.per_node) return kc * kb.transpose();
  const int n = pool.num_states;
  Eigen::MatrixXd out(kb.rows(), kb.rows());
  for (int m = 0; m < kb.rows(); ++m) {
    out.col(m).noalias() =
        kc.middleCols(static_cast<Eigen::Index>(m) * n, n) * kb.row(m).transpose();
  }
  return out;
}

// The block of (Kb C)-shaped `z` (inputs x rows) that K's own entries meet.
Eigen::MatrixXd FromBlockRows(const GapPool& pool, const Eigen::MatrixXd& z) {
  if (!pool.per_node) return z.cwiseProduct(pool.own_mask);
  const int n = pool.num_states;
  Eigen::MatrixXd g(pool.num_nodes, n);
  for (int l = 0; l < pool.num_nodes; ++l)
    g.row(l) = z.block(l, static_cast<Eigen::Index>(l) * n, 1, n);
  return g;
}

Eigen::MatrixXd Masked(const GapPool& pool, const Eigen::MatrixXd& k) {
  return pool.per_node ? k : k.cwiseProduct(pool.own_mask);
}

}  // namespace

GainPerturbation PerturbationAt(const GapPool& pool, const Eigen::MatrixXd& k,
                                const Eigen::MatrixXd& b_k, const Eigen::VectorXd& q, int threads) {
  if (k.rows() != pool.num_nodes) {
    throw InputError("gap statistics: a gain of " + std::to_string(k.rows()) +
                     " rows for a pool of " + std::to_string(pool.num_nodes) + " control nodes");
  }
  GainPerturbation p;
  const Eigen::MatrixXd h = b_k.transpose() * q.asDiagonal() * b_k;  // e'Qe = y'Hy
  const Eigen::MatrixXd masked = Masked(pool, k);
  const double a2 = pool.amplitude * pool.amplitude;
  p.cov_y =
      a2 * TimesBlockRowsTransposed(pool, BlockRowsTimes(pool, masked, pool.covariance), masked);
  const int f = pool.factors;
  // q = w' G_s w with w ~ N(0, I), G_s = Y_s'HY_s, Y_s = a Kb D_s: E[q | s] = tr G_s,
  // E[q^2 | s] = 2 |G_s|^2 + (tr G_s)^2, so m4 = E q^2 - (tr WQ)^2 with tr WQ = tr(cov_y H) exact.
  std::vector<double> chunk_second(Chunks(pool), 0.0);
  ParallelFor(Chunks(pool), ThreadsFor(pool, k, threads), [&](int c) {
    const auto [first, cols] = ChunkColumns(pool, c);
    const Eigen::MatrixXd y =
        pool.amplitude * BlockRowsTimes(pool, masked, pool.gaps.middleCols(first, cols));
    const Eigen::MatrixXd hy = h * y;
    Eigen::MatrixXd g(f, f);
    for (Eigen::Index j = 0; j < cols; j += f) {
      g.noalias() = y.middleCols(j, f).transpose() * hy.middleCols(j, f);
      chunk_second[c] +=
          pool.weight[(first + j) / f] * (2.0 * g.squaredNorm() + g.trace() * g.trace());
    }
  });
  double second = 0.0;
  for (double v : chunk_second) second += v;
  const double tr_wq = (p.cov_y * h).trace();
  p.stats.mean = Eigen::VectorXd::Zero(b_k.rows());
  p.stats.w = b_k * p.cov_y * b_k.transpose();
  p.stats.m3 = Eigen::VectorXd::Zero(b_k.rows());
  p.stats.m4 = second - tr_wq * tr_wq;
  return p;
}

Eigen::MatrixXd PerturbationGradient(const GapPool& pool, const Eigen::MatrixXd& k,
                                     const GainPerturbation& p, const Eigen::MatrixXd& gamma,
                                     double beta, const Eigen::MatrixXd& b_k,
                                     const Eigen::VectorXd& q, int threads) {
  const Eigen::MatrixXd h = b_k.transpose() * q.asDiagonal() * b_k;
  const double tr_wq = (p.cov_y * h).trace();
  const double a2 = pool.amplitude * pool.amplitude;
  const int f = pool.factors;
  const Eigen::MatrixXd masked = Masked(pool, k);
  // Through cov_y = a^2 Kb C Kb' (Gamma; m4's -(tr WQ)^2 adds -2 beta tr(WQ) H to it) and
  // through each sample's Y_s = a Kb D_s: d/dY_s of beta w_s (2 |Y'HY|^2 + (tr Y'HY)^2).
  Eigen::MatrixXd grad = FromBlockRows(pool, 2.0 * a2 * (gamma - 2.0 * beta * tr_wq * h) *
                                                 BlockRowsTimes(pool, masked, pool.covariance));
  if (beta == 0.0 || pool.samples() == 0) return grad;
  std::vector<Eigen::MatrixXd> chunk_grad(Chunks(pool));
  ParallelFor(Chunks(pool), ThreadsFor(pool, k, threads), [&](int c) {
    const auto [first, cols] = ChunkColumns(pool, c);
    const Eigen::MatrixXd y =
        pool.amplitude * BlockRowsTimes(pool, masked, pool.gaps.middleCols(first, cols));
    const Eigen::MatrixXd hy = h * y;
    Eigen::MatrixXd y_bar(y.rows(), cols), g(f, f);
    for (Eigen::Index j = 0; j < cols; j += f) {
      const auto hys = hy.middleCols(j, f);
      g.noalias() = y.middleCols(j, f).transpose() * hys;
      y_bar.middleCols(j, f) =
          beta * pool.weight[(first + j) / f] * (8.0 * hys * g + 4.0 * g.trace() * hys);
    }
    chunk_grad[c] = pool.amplitude * BlockRowsGradient(pool, y_bar, first, cols);
  });
  for (const Eigen::MatrixXd& g : chunk_grad) grad += g;
  return grad;
}

RiskOrigin OriginOfRisk(const GapPool& pool, const Eigen::MatrixXd& k, const Eigen::MatrixXd& b_k,
                        const Eigen::VectorXd& q, int early_steps) {
  RiskOrigin o;
  const GainPerturbation p = PerturbationAt(pool, k, b_k, q);
  const Eigen::MatrixXd h = b_k.transpose() * q.asDiagonal() * b_k;
  const Eigen::MatrixXd masked = Masked(pool, k);
  const int f = pool.factors;
  double early = 0.0, all = 0.0;
  Eigen::MatrixXd g(f, f);
  for (int c = 0; c < Chunks(pool); ++c) {
    const auto [first, cols] = ChunkColumns(pool, c);
    const Eigen::MatrixXd y =
        pool.amplitude * BlockRowsTimes(pool, masked, pool.gaps.middleCols(first, cols));
    const Eigen::MatrixXd hy = h * y;
    for (Eigen::Index j = 0; j < cols; j += f) {
      const int s = static_cast<int>((first + j) / f);
      g.noalias() = y.middleCols(j, f).transpose() * hy.middleCols(j, f);
      const double second = pool.weight[s] * (2.0 * g.squaredNorm() + g.trace() * g.trace());
      all += second;
      if (pool.step[s] < early_steps) early += second;
    }
  }
  o.m4_share_early = all > 0.0 ? early / all : 0.0;
  const double tr_wq = (p.cov_y * h).trace();
  for (int state = 0; state < kWadcStatesPerGenerator; ++state) {
    Eigen::MatrixXd k_state = Eigen::MatrixXd::Zero(k.rows(), k.cols());
    for (int j = state; j < k.cols(); j += kWadcStatesPerGenerator) k_state.col(j) = k.col(j);
    const double alone = (PerturbationAt(pool, k_state, b_k, q).cov_y * h).trace();
    o.w_share_by_state(state) = tr_wq > 0.0 ? alone / tr_wq : 0.0;
  }
  return o;
}

namespace {

// The pool with the fourth-moment samples `chosen`, weighted `weight`.
GapPool WithSamples(const GapPool& pool, const std::vector<int>& chosen,
                    std::vector<double> weight) {
  GapPool out = pool;
  out.gaps.resize(pool.gaps.rows(), static_cast<Eigen::Index>(chosen.size()) * pool.factors);
  out.group.clear();
  out.step.clear();
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    out.gaps.middleCols(static_cast<Eigen::Index>(i) * pool.factors, pool.factors) =
        pool.sample(chosen[i]);
    out.group.push_back(pool.group[chosen[i]]);
    out.step.push_back(pool.step[chosen[i]]);
  }
  out.weight = std::move(weight);
  return out;
}

}  // namespace

GapPool WithoutGroup(const GapPool& pool, int g) {
  const long steps = pool.raw_samples - pool.group_steps[g];
  const double scale = static_cast<double>(pool.raw_samples) / static_cast<double>(steps);
  std::vector<int> chosen;
  std::vector<double> weight;
  for (int s = 0; s < pool.samples(); ++s) {
    if (pool.group[s] == g) continue;
    chosen.push_back(s);
    weight.push_back(pool.weight[s] * scale);
  }
  GapPool out = WithSamples(pool, chosen, weight);
  out.covariance =
      (pool.covariance * static_cast<double>(pool.raw_samples) - pool.group_covariance[g]) /
      static_cast<double>(steps);
  out.group_covariance.erase(out.group_covariance.begin() + g);
  out.group_steps.erase(out.group_steps.begin() + g);
  for (int& group : out.group) group -= group > g ? 1 : 0;
  out.raw_samples = steps;
  return out;
}

GapPool Subsample(const GapPool& pool, int samples, std::uint64_t seed) {
  if (samples <= 0 || samples >= pool.samples()) return pool;
  std::mt19937_64 rng(seed);
  std::discrete_distribution<int> pick(pool.weight.begin(), pool.weight.end());
  double total = 0.0;
  for (double w : pool.weight) total += w;
  std::vector<int> chosen(samples);
  for (int& s : chosen) s = pick(rng);
  return WithSamples(pool, chosen, std::vector<double>(samples, total / samples));
}

}  // namespace wadc
