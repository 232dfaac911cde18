# The numerical core: grid model, simulation, analysis, scenario I/O. No DDS here.
add_library(wadc_core
  case.cpp
  design_optimizer.cpp
  disturbance.cpp
  exact_design.cpp
  plant.cpp
  exciter.cpp
  gap_statistics.cpp
  grid_ode.cpp
  linear_model.cpp
  lqr_cost.cpp
  lyapunov.cpp
  mode_estimate.cpp
  machine_model.cpp
  matrix_io.cpp
  network.cpp
  power_flow.cpp
  reduced_network.cpp
  riccati.cpp
  rollout.cpp
  scenario.cpp
  sgdmax.cpp
  simulation.cpp
  small_signal.cpp
  structured_gain.cpp
  training.cpp
  wams_channel.cpp
  yaml_node.cpp
)
target_include_directories(wadc_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wadc_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  SUNDIALS::arkode SUNDIALS::nvecserial)
