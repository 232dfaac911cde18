// Slow coherency (Chow): generators grouped by the slow eigen-subspace of the
// electromechanical model, the buses with them, and the tie lines between the groups.
// Model: classical machines (a constant emf behind r_a + j x'_d) at the power-flow operating
// point, loads and VSC injections as constant admittances, the network's P-angle stiffness
// (symmetric part, as in Chow's lossless model) reduced onto the internal nodes:
// M d2(delta)/dt2 = -K delta, M = 2H/omega0. The r slowest modes (the first one the common
// motion, at 0 Hz) span the slow subspace V (generators x r); Gaussian elimination with
// complete pivoting on V picks one reference machine per group, and each generator (and bus,
// by its angle's share in the slow modes) joins the reference with the largest entry of
// V V_ref^-1.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "core/io/case.hpp"
#include "core/io/power_flow_result.hpp"

namespace wadc {

struct CoherentGroups {
  std::vector<int> reference;           // each group's reference generator (index)
  std::vector<int> group_of_generator;  // from 0
  std::vector<int> group_of_bus;        // from 0, in the case's bus order
  std::vector<int> tie_lines;           // branch indices whose ends lie in different groups
  Eigen::VectorXd slow_mode_hz;         // the r slow modes' frequencies, the first 0
  int num_groups() const { return static_cast<int>(reference.size()); }
};

// Throws InputError when `groups` is not in [1, number of generators] or a generator has no
// dynamic data.
CoherentGroups SlowCoherency(const Case& c, const PowerFlowResult& pf, int groups);

// The case with the groups as its areas (area k + 1 is group k, named by its reference
// machine) and the WAMS graph of the groups that share a tie line.
Case WithCoherentAreas(const Case& c, const CoherentGroups& groups);

// How many generators fall in the group matched to their own area of the case, under the
// one-to-one matching of groups to areas that makes the most agree.
int GeneratorsInMatchingArea(const Case& c, const CoherentGroups& groups);

}  // namespace wadc
