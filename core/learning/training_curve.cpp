#include "core/learning/training_curve.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/io/atomic_file.hpp"

namespace wadc {

void StartCurve(const std::filesystem::path& curve) {
  WriteFileAtomically(curve.string(),
                      "iteration,L,R0,state_cost,Rc,lambda,gradient_norm,diverged_samples,"
                      "step_rejected,seconds,L_expected,R0_expected,Rc_expected\n");
}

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

}  // namespace wadc
