// Feedback gains on the paper's states: u = -K x, K rows = control inputs in u's order
// ([dV of every SG; dP of every VSC], or the SG rows only), columns = the 64 states.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "core/io/case.hpp"

namespace wadc {

// Reads K from CSV and checks its shape: num_generators or num_generators + num_vscs rows,
// 4 * num_generators columns, finite entries. Errors name the file and the expectation.
Eigen::MatrixXd LoadGain(const std::string& path, int num_generators, int num_vscs);

// A control node of the WADC: the exciter of one SG or the active power of one VSC.
struct ControlNode {
  std::string id;  // "G3.dV", "V1.dP"
  int area = 0;
  int generator = -1;  // the SG whose exciter it drives (its own state arrives undelayed)
};

// The control nodes of a design in u's order: the 16 SGs, then (with VSCs) the 3 VSCs.
std::vector<ControlNode> ControlNodes(const Case& c, bool with_vscs);

// The WAMS sparsity pattern of the paper (section III): entry (l, 4i + k) is 1 when control
// node l may use SG i's state (its area and SG i's area communicate in the case's area
// graph, or are the same), 0 otherwise.
Eigen::MatrixXd CommunicationPattern(const Case& c, bool with_vscs);

// Throws InputError naming `source`, the control node and the SG when K (the SG rows, or
// the SG and VSC rows) has a nonzero entry outside the WAMS pattern: the gain of a
// distributed run, whose agents receive only the PMU frames of the areas theirs
// communicate with.
void RequireWamsPattern(const Eigen::MatrixXd& k, const Case& c, const std::string& source);

// The SGs whose states a row of K uses (a nonzero among their 4 entries), in SG order: the
// WAMS links that control node depends on.
std::vector<int> UsedLinks(const Eigen::Ref<const Eigen::RowVectorXd>& gain_row);

// K's shape (a row per node, num_states columns): 0 on the 4 entries of each node's own SG,
// whose state it reads undelayed, 1 on those that reach it through a WAMS link.
Eigen::MatrixXd RemoteStateMask(const std::vector<ControlNode>& nodes, int num_states);

// Number of free entries n_K of a pattern.
int FreeEntries(const Eigen::MatrixXd& pattern);

// The DARE-optimal gain of the discrete model (a, b) for Q = diag(q_per_generator repeated
// over the SGs) and R = diag(r on the SG inputs, r_vsc (default r) on the VSC inputs), over
// the SG inputs (and the VSC inputs `with_vscs`); with `structured`, projected onto the WAMS
// pattern (not optimal then, but often stabilizing).
Eigen::MatrixXd ReferenceLqrGain(const Case& c, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                 const Eigen::Vector4d& q_per_generator, double r, bool with_vscs,
                                 bool structured, std::optional<double> r_vsc = std::nullopt);

}  // namespace wadc
