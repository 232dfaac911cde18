// The IEEE 68-bus case with the VSCs as control nodes (the VSC design, a 19 x 64 gain),
// linearized at dt = 0.01 s, with its WAMS pattern and the LQR gain projected onto it (R = 100 I):
// what the learning benchmarks and the batched-rollout tests start from, built once a process.
#pragma once

#include <string>

#include "core/control/structured_gain.hpp"
#include "core/learning/training_scenario.hpp"

namespace wadc::test {

struct Vsc68 {
  Case c = LoadCase(std::string(WADC_SOURCE_DIR) + "/scenarios/cases/ieee68.yaml");
  LinearizedCase lc = LinearizeCase(c, ModelOrder::kFourth, ExciterChoice::kPaper, 0.01);
  Eigen::MatrixXd pattern = CommunicationPattern(c, true);
  Eigen::MatrixXd k = ReferenceLqrGain(c, lc.linear.a, lc.linear.b, Eigen::Vector4d::Ones(),
                                       kShippedInputWeight, true, true);
};

inline const Vsc68& Case68() {
  static const Vsc68 v;
  return v;
}

}  // namespace wadc::test
