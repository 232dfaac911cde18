# What and when an actuator commands, and which WAMS links it waits for: plain C++ over
# core's channel model, no DDS (tests/actuator_test.cpp drives it step by step).
add_library(wadc_actuator STATIC actuator.cpp link_health.cpp)
target_include_directories(wadc_actuator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wadc_actuator PUBLIC wadc_core spdlog::spdlog)

# The agent process: its loop over DDS, its PMU publishers, its report.
add_library(wadc_agent STATIC agent.cpp agent_main.cpp agent_report.cpp pmu_publishers.cpp)
target_link_libraries(wadc_agent PUBLIC wadc_actuator wadc_process)

# Its three roles (process/roles.hpp), one program each.
add_executable(area_agent area_agent_main.cpp)
add_executable(vsc_agent vsc_agent_main.cpp)
add_executable(pmu_publisher pmu_publisher_main.cpp)
foreach(program IN ITEMS area_agent vsc_agent pmu_publisher)
  target_link_libraries(${program} PRIVATE wadc_agent)
endforeach()
