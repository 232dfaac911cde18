# The trainer process: SGDmax on the linear model, its rollouts in-process or spread over
# `trainer worker` processes over DDS (comm/rollout_service).
add_executable(trainer main.cpp)
target_link_libraries(trainer PRIVATE wadc_commands)
