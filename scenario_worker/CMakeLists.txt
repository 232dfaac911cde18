# The scenario worker process: runs of designs on test scenarios requested by a sweep over
# DDS (scenario_run_service.hpp); `wadc reproduce --workers N` starts N of them, and any
# host can start more by hand.
add_library(wadc_scenario_worker STATIC run_wire.cpp scenario_worker.cpp sweep_client.cpp)
target_include_directories(wadc_scenario_worker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wadc_scenario_worker PUBLIC wadc_process wadc_core)

add_executable(scenario_worker main.cpp)
target_link_libraries(scenario_worker PRIVATE wadc_scenario_worker)
