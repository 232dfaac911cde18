#include "core/control/structured_gain.hpp"

#include "core/analysis/riccati.hpp"
#include "core/error.hpp"
#include "core/io/matrix_io.hpp"
#include "core/models/machine_model.hpp"

namespace wadc {

Eigen::MatrixXd LoadGain(const std::string& path, int num_generators, int num_vscs) {
  const Eigen::MatrixXd k = ReadMatrixCsv(path);
  const int states = kWadcStatesPerGenerator * num_generators;
  if (k.cols() != states || (k.rows() != num_generators && k.rows() != num_generators + num_vscs)) {
    throw InputError(path + ": gain is " + std::to_string(k.rows()) + "x" +
                     std::to_string(k.cols()) + ", expected " + std::to_string(num_generators) +
                     " (SG) or " + std::to_string(num_generators + num_vscs) +
                     " (SG+VSC) rows and " + std::to_string(states) + " columns");
  }
  return k;
}

std::vector<ControlNode> ControlNodes(const Case& c, bool with_vscs) {
  std::vector<ControlNode> nodes;
  for (int g = 0; g < static_cast<int>(c.generators.size()); ++g) {
    nodes.push_back({c.generators[g].id + ".dV", c.AreaOfGenerator(g), g});
  }
  if (with_vscs) {
    for (int v = 0; v < static_cast<int>(c.vscs.size()); ++v) {
      nodes.push_back({c.vscs[v].id + ".dP", c.AreaOfVsc(v), -1});
    }
  }
  return nodes;
}

Eigen::MatrixXd CommunicationPattern(const Case& c, bool with_vscs) {
  const std::vector<ControlNode> nodes = ControlNodes(c, with_vscs);
  const int ng = static_cast<int>(c.generators.size());
  Eigen::MatrixXd pattern =
      Eigen::MatrixXd::Zero(static_cast<int>(nodes.size()), kWadcStatesPerGenerator * ng);
  for (int l = 0; l < pattern.rows(); ++l) {
    for (int i = 0; i < ng; ++i) {
      if (c.AreasCommunicate(nodes[l].area, c.AreaOfGenerator(i))) {
        pattern.block(l, kWadcStatesPerGenerator * i, 1, kWadcStatesPerGenerator).setOnes();
      }
    }
  }
  return pattern;
}

void RequireWamsPattern(const Eigen::MatrixXd& k, const Case& c, const std::string& source) {
  const int ng = static_cast<int>(c.generators.size());
  const std::vector<ControlNode> nodes = ControlNodes(c, k.rows() > ng);
  const Eigen::MatrixXd pattern = CommunicationPattern(c, k.rows() > ng);
  if (pattern.rows() != k.rows() || pattern.cols() != k.cols())
    return;  // LoadGain checked the shape
  for (int l = 0; l < k.rows(); ++l) {
    for (int i = 0; i < ng; ++i) {
      const auto block = k.block(l, kWadcStatesPerGenerator * i, 1, kWadcStatesPerGenerator);
      if (pattern(l, kWadcStatesPerGenerator * i) != 0.0 || block.isZero(0.0)) continue;
      throw InputError(source + ": the gain of " + nodes[l].id + " (row " + std::to_string(l + 1) +
                       ") uses " + c.generators[i].id + " of area " +
                       std::to_string(c.AreaOfGenerator(i)) + ", which area " +
                       std::to_string(nodes[l].area) +
                       " does not communicate with in the case's WAMS graph: a distributed run's "
                       "agents receive only the PMU frames of the areas theirs communicate with");
    }
  }
}

std::vector<int> UsedLinks(const Eigen::Ref<const Eigen::RowVectorXd>& gain_row) {
  std::vector<int> used;
  for (int i = 0; i < gain_row.size() / kWadcStatesPerGenerator; ++i) {
    if (!gain_row.segment<kWadcStatesPerGenerator>(kWadcStatesPerGenerator * i).isZero(0.0))
      used.push_back(i);
  }
  return used;
}

Eigen::MatrixXd RemoteStateMask(const std::vector<ControlNode>& nodes, int num_states) {
  Eigen::MatrixXd mask = Eigen::MatrixXd::Ones(static_cast<Eigen::Index>(nodes.size()), num_states);
  for (std::size_t l = 0; l < nodes.size(); ++l) {
    if (nodes[l].generator >= 0) {
      mask.block(static_cast<Eigen::Index>(l), kWadcStatesPerGenerator * nodes[l].generator, 1,
                 kWadcStatesPerGenerator)
          .setZero();
    }
  }
  return mask;
}

int FreeEntries(const Eigen::MatrixXd& pattern) {
  return static_cast<int>((pattern.array() != 0.0).count());
}

Eigen::MatrixXd ReferenceLqrGain(const Case& c, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                 const Eigen::Vector4d& q_per_generator, double r, bool with_vscs,
                                 bool structured, std::optional<double> r_vsc) {
  const int ng = static_cast<int>(c.generators.size());
  const int m = with_vscs ? static_cast<int>(b.cols()) : ng;
  const Eigen::VectorXd q = q_per_generator.replicate(ng, 1);
  Eigen::VectorXd r_per_input = Eigen::VectorXd::Constant(m, r);
  r_per_input.tail(m - ng).setConstant(r_vsc.value_or(r));
  Eigen::MatrixXd k = LqrGain(a, b.leftCols(m), q.asDiagonal(), r_per_input.asDiagonal());
  if (structured) k = k.cwiseProduct(CommunicationPattern(c, with_vscs));
  return k;
}

}  // namespace wadc
