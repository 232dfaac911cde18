#include "core/analysis/coherency.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <set>
#include <tuple>

#include "core/error.hpp"
#include "core/models/network.hpp"

namespace wadc {

namespace {

using Complex = std::complex<double>;

// The network's dP/d(angle) over the buses and, after them, one internal node per
// generator behind r_a + j x'_d; loads and VSCs as admittances at their power-flow voltage.
Eigen::MatrixXd AngleStiffness(const Case& c, const PowerFlowResult& pf) {
  const int nb = static_cast<int>(c.buses.size());
  const int ng = static_cast<int>(c.generators.size());
  NetworkChanges shunts;
  for (int i = 0; i < nb; ++i) {
    const Complex net_load(pf.p_load(i) - pf.p_vsc(i), pf.q_load(i) - pf.q_vsc(i));
    if (net_load != 0.0)
      shunts.bus_shunts.emplace_back(i, std::conj(net_load) / std::norm(pf.vm(i)));
  }
  Eigen::MatrixXcd y = Eigen::MatrixXcd::Zero(nb + ng, nb + ng);
  y.topLeftCorner(nb, nb) = BusAdmittance(c, shunts);
  Eigen::VectorXcd v(nb + ng);
  v.head(nb) = pf.Voltage();
  for (int g = 0; g < ng; ++g) {
    const int b = c.BusIndex(c.generators[g].bus);
    const Complex z(c.generators[g].ra, c.generators[g].xd_prime);
    const Complex current = std::conj(Complex(pf.p_gen(b), pf.q_gen(b)) / v(b));
    v(nb + g) = v(b) + z * current;
    const Complex ys = 1.0 / z;
    y(nb + g, nb + g) += ys;
    y(b, b) += ys;
    y(nb + g, b) -= ys;
    y(b, nb + g) -= ys;
  }
  return PowerInjectionJacobian(y, v).d_angle.real();
}

// Rows of `v` chosen by Gaussian elimination with complete pivoting: the most independent
// generators of the slow subspace, one per group.
std::vector<int> ReferenceRows(Eigen::MatrixXd v) {
  std::vector<int> rows;
  std::vector<bool> row_used(v.rows(), false), column_used(v.cols(), false);
  for (int k = 0; k < v.cols(); ++k) {
    int pi = -1, pj = -1;
    for (int i = 0; i < v.rows(); ++i) {
      for (int j = 0; j < v.cols(); ++j) {
        if (row_used[i] || column_used[j]) continue;
        if (pi < 0 || std::abs(v(i, j)) > std::abs(v(pi, pj))) pi = i, pj = j;
      }
    }
    row_used[pi] = column_used[pj] = true;
    rows.push_back(pi);
    for (int i = 0; i < v.rows(); ++i) {
      if (i != pi) v.row(i) -= v(i, pj) / v(pi, pj) * v.row(pi);
    }
  }
  return rows;
}

std::vector<int> ArgMaxOfRows(const Eigen::MatrixXd& m) {
  std::vector<int> out(m.rows());
  for (int i = 0; i < m.rows(); ++i) m.row(i).maxCoeff(&out[i]);
  return out;
}

// Above this many groups or areas the best matching is found greedily (9! orders at most).
constexpr int kMaxExhaustiveMatching = 9;

// Pairs of the largest counts first, each group and area used once.
int GreedyMatching(const std::vector<std::vector<int>>& count) {
  std::vector<std::tuple<int, int, int>> cells;
  for (int k = 0; k < static_cast<int>(count.size()); ++k) {
    for (int a = 0; a < static_cast<int>(count[k].size()); ++a)
      cells.emplace_back(-count[k][a], k, a);
  }
  std::sort(cells.begin(), cells.end());
  std::set<int> groups_used, areas_used;
  int agree = 0;
  for (const auto& [minus, k, a] : cells) {
    if (groups_used.count(k) || areas_used.count(a)) continue;
    groups_used.insert(k);
    areas_used.insert(a);
    agree -= minus;
  }
  return agree;
}

}  // namespace

CoherentGroups SlowCoherency(const Case& c, const PowerFlowResult& pf, int groups) {
  RequireMachineDynamics(c);
  const int nb = static_cast<int>(c.buses.size());
  const int ng = static_cast<int>(c.generators.size());
  if (groups < 1 || groups > ng) {
    throw InputError(fmt::format("{}: --groups {}: expected 1 to {} (the generators)",
                                 c.source_file, groups, ng));
  }
  const Eigen::MatrixXd k = AngleStiffness(c, pf);
  const Eigen::MatrixXd k_bb = k.topLeftCorner(nb, nb);
  // Bus angles follow the internal ones where the buses' injections stay balanced.
  const Eigen::MatrixXd bus_share = -k_bb.partialPivLu().solve(k.topRightCorner(nb, ng));
  const Eigen::MatrixXd k_red =
      k.bottomRightCorner(ng, ng) + k.bottomLeftCorner(ng, nb) * bus_share;
  Eigen::VectorXd inertia(ng);
  for (int g = 0; g < ng; ++g) inertia(g) = 2.0 * c.generators[g].h_s / c.omega0();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(
      0.5 * (k_red + k_red.transpose()), inertia.asDiagonal().toDenseMatrix());
  if (modes.info() != Eigen::Success) {
    throw SolverError(c.source_file + ": the electromechanical modes did not converge");
  }
  // Ascending omega^2: the first `groups` are the slow modes.
  const Eigen::MatrixXd slow = modes.eigenvectors().leftCols(groups);
  CoherentGroups out;
  out.slow_mode_hz =
      modes.eigenvalues().head(groups).cwiseMax(0.0).cwiseSqrt() / (2.0 * std::numbers::pi);
  out.reference = ReferenceRows(slow);
  Eigen::MatrixXd slow_ref(groups, groups);
  for (int j = 0; j < groups; ++j) slow_ref.row(j) = slow.row(out.reference[j]);
  const Eigen::MatrixXd to_ref = slow_ref.inverse();
  out.group_of_generator = ArgMaxOfRows(slow * to_ref);
  out.group_of_bus = ArgMaxOfRows(bus_share * slow * to_ref);
  for (int g = 0; g < ng; ++g) {
    out.group_of_bus[c.BusIndex(c.generators[g].bus)] = out.group_of_generator[g];
  }
  for (int i = 0; i < static_cast<int>(c.branches.size()); ++i) {
    const Branch& br = c.branches[i];
    if (out.group_of_bus[c.BusIndex(br.from)] != out.group_of_bus[c.BusIndex(br.to)]) {
      out.tie_lines.push_back(i);
    }
  }
  return out;
}

Case WithCoherentAreas(const Case& c, const CoherentGroups& groups) {
  Case out = c;
  out.areas.clear();
  for (int k = 0; k < groups.num_groups(); ++k) {
    out.areas.push_back({k + 1, fmt::format("coherent group {} (reference {})", k + 1,
                                            c.generators[groups.reference[k]].id)});
  }
  for (std::size_t i = 0; i < out.buses.size(); ++i) out.buses[i].area = groups.group_of_bus[i] + 1;
  std::set<std::pair<int, int>> edges;
  for (int i : groups.tie_lines) {
    const int a = out.buses[out.BusIndex(c.branches[i].from)].area;
    const int b = out.buses[out.BusIndex(c.branches[i].to)].area;
    edges.insert({std::min(a, b), std::max(a, b)});
  }
  out.communication.assign(edges.begin(), edges.end());
  return out;
}

int GeneratorsInMatchingArea(const Case& c, const CoherentGroups& groups) {
  std::vector<int> area_ids;
  for (const Area& a : c.areas) area_ids.push_back(a.id);
  // count[group][area]: generators of the group in that area of the case.
  const int na = static_cast<int>(area_ids.size()), nk = groups.num_groups();
  std::vector<std::vector<int>> count(nk, std::vector<int>(na, 0));
  for (int g = 0; g < static_cast<int>(c.generators.size()); ++g) {
    const int a =
        std::find(area_ids.begin(), area_ids.end(), c.AreaOfGenerator(g)) - area_ids.begin();
    ++count[groups.group_of_generator[g]][a];
  }
  if (std::max(na, nk) > kMaxExhaustiveMatching) return GreedyMatching(count);
  // Every assignment of distinct areas to groups (padded with "no area").
  std::vector<int> order(std::max(na, nk));
  std::iota(order.begin(), order.end(), 0);
  int best = 0;
  do {
    int agree = 0;
    for (int k = 0; k < nk; ++k) agree += order[k] < na ? count[k][order[k]] : 0;
    best = std::max(best, agree);
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

}  // namespace wadc
