# The numerical core, no DDS, grouped by what it is:
#   io/        the case, scenario and matrix files (parameter data apart from equations)
#   models/    the network and machine models, the nonlinear plant, disturbances
#   analysis/  power flow, linearization, small-signal and mode estimation, Riccati and
#              Lyapunov equations (a gain's expected cost), the delay margin of a delayed loop,
#              the simulation routine
#   control/   the WAMS channel, the structured gain and its closed-loop rollouts, the delay
#              compensator baseline
#   learning/  the costs, the risk's statistics, SGDmax and the converged designs
#   experiments/  the paper's Section V: test sets, runs of a design over them, measures;
#              a gain's delay margin on the 6th-order plant
add_library(wadc_core
  io/case.cpp
  io/scenario.cpp
  io/yaml_node.cpp
  io/matrix_io.cpp
  io/atomic_file.cpp
  models/network.cpp
  models/reduced_network.cpp
  models/machine_model.cpp
  models/exciter.cpp
  models/grid_ode.cpp
  models/plant.cpp
  models/disturbance.cpp
  analysis/power_flow.cpp
  analysis/linear_model.cpp
  analysis/small_signal.cpp
  analysis/mode_estimate.cpp
  analysis/riccati.cpp
  analysis/lyapunov.cpp
  analysis/delay_margin.cpp
  analysis/gain_cost.cpp
  analysis/modal_measures.cpp
  analysis/simulation.cpp
  control/wams_attack.cpp
  control/wams_channel.cpp
  control/delay_compensator.cpp
  control/structured_gain.cpp
  control/rollout.cpp
  control/rollout_kernel.cpp
  learning/lqr_cost.cpp
  learning/sgdmax.cpp
  learning/training.cpp
  learning/gap_statistics.cpp
  learning/exact_design.cpp
  learning/design_optimizer.cpp
  experiments/test_sets.cpp
  experiments/scenario_runs.cpp
  experiments/sweep.cpp
  experiments/plant_delay_margin.cpp
)
# The batched rollouts' kernel gives the same bits on every instruction set it is built for
# only without a * b + c fused into one rounding where the target has FMA (the baseline has not).
set_source_files_properties(control/rollout_kernel.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(wadc_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wadc_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json fmt::fmt
  SUNDIALS::arkode SUNDIALS::nvecserial)
