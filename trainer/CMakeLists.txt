# The trainer process: SGDmax on the linear model, its rollouts in-process or spread over
# `trainer worker` processes over DDS (rollout_service.hpp). Its command is also `wadc train`.
add_library(wadc_trainer STATIC rollout_client.cpp rollout_wire.cpp rollout_worker.cpp train_command.cpp)
target_include_directories(wadc_trainer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wadc_trainer PUBLIC wadc_process wadc_core)

add_executable(trainer main.cpp)
target_link_libraries(trainer PRIVATE wadc_trainer)
