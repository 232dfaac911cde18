add_executable(vsc_agent main.cpp)
target_link_libraries(vsc_agent PRIVATE wadc_process)
