// What a trained design's K.json says of it beside its optimizer's own figures: the scenario,
// the case and its fingerprint, the risk constraint, the statistics' channel, the WAMS pattern
// and the wall time.
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "core/learning/training_scenario.hpp"

namespace wadc {

// `resumed_from`: the iteration a resumed run began at (0: from the start).
nlohmann::json DesignMetadata(const TrainingScenario& s, const Eigen::MatrixXd& pattern,
                              double wall_s, long resumed_from);

}  // namespace wadc
