# What every process main shares: the process options, the error-to-exit-code mapping, the
# JSON of a run's measures, the roles of a case (which agents a run has) and their DDS
# Security permissions, and the worker pool of the trainer's and the sweep's services.
add_library(wadc_process STATIC permissions.cpp process_options.cpp roles.cpp run_app.cpp
  payload_checks.cpp run_report.cpp step_profile.cpp worker_pool.cpp)
target_include_directories(wadc_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wadc_process PUBLIC wadc_comm CLI11::CLI11 spdlog::spdlog
  nlohmann_json::nlohmann_json)
