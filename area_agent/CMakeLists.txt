add_executable(area_agent main.cpp)
target_link_libraries(area_agent PRIVATE wadc_process)
