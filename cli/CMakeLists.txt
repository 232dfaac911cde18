# The user's entry point `wadc <command>`; `wadc train` is the trainer's command (trainer/).
add_library(wadc_commands STATIC
  areas_command.cpp
  export_command.cpp
  grid_commands.cpp
  import_command.cpp
  launch_command.cpp
  launch_training.cpp
  margin_command.cpp
  plots.cpp
  record_command.cpp
  recording.cpp
  replay_command.cpp
  process_group.cpp
  reproduce_command.cpp
  reproduce_outputs.cpp
  study_file.cpp
  run_summary.cpp
  security_command.cpp
  shared_memory.cpp
  simulate_command.cpp
  train_commands.cpp
  worker_processes.cpp
)
target_include_directories(wadc_commands PUBLIC ${PROJECT_SOURCE_DIR})
find_package(SQLiteCpp REQUIRED)
target_link_libraries(wadc_commands PUBLIC SQLiteCpp wadc_process wadc_trainer wadc_scenario_worker wadc_core CLI11::CLI11
  nlohmann_json::nlohmann_json spdlog::spdlog)
target_compile_definitions(wadc_commands PRIVATE WADC_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
  WADC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(wadc main.cpp)
target_link_libraries(wadc PRIVATE wadc_commands)
