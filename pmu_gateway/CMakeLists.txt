# The PMU gateway: a run's PMU frames as IEEE C37.118.2 over TCP (docs/c37118.md). Its
# stations and TCP servers need no DDS (wadc_pmu_stations); the process adds the run's
# subscriptions through comm/.
add_library(wadc_pmu_stations STATIC pmu_stations.cpp c37118_server.cpp c37118_client.cpp)
target_include_directories(wadc_pmu_stations PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wadc_pmu_stations PUBLIC wadc_c37118 wadc_core)

add_executable(pmu_gateway gateway.cpp pmu_gateway_main.cpp)
target_link_libraries(pmu_gateway PRIVATE wadc_pmu_stations wadc_process)
