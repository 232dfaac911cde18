add_executable(pmu_publisher main.cpp)
target_link_libraries(pmu_publisher PRIVATE wadc_process)
