// The paper's linear design model run as a plant, beside the nonlinear ones of
// core/models/plant.hpp.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "core/analysis/linear_model.hpp"
#include "core/models/plant.hpp"

namespace wadc {

// The linear design model as a plant (scenario `plant: {model: linear}`): the paper's 4
// states per SG, x_{k+1} = A x_k + B (u_k + the disturbances' input pulses), speed kicks
// added to omega at their time. Bus frequencies are the generator speeds' (the model has
// no network frequencies); terminal voltages and VSC powers are not modelled (NaN).
class LinearPlant final : public Plant {
 public:
  LinearPlant(const Case& c, LinearModel lin, DisturbanceSchedule disturbances,
              PlantOptions options = {});
  void Step(const Eigen::VectorXd& u) override;
  const PlantOutputs& outputs() const override { return outputs_; }
  int num_inputs() const override { return static_cast<int>(lin_.b.cols()); }

 private:
  void ApplyKicks();

  const Case& case_;
  LinearModel lin_;
  DisturbanceSchedule disturbances_;
  PlantOptions options_;
  long step_index_ = 0;
  std::vector<bool> kicked_;
  PlantOutputs outputs_;
};

}  // namespace wadc
