add_executable(grid_sim main.cpp grid_server.cpp)
target_link_libraries(grid_sim PRIVATE wadc_process)
