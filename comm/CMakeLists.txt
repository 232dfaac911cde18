# The DDS plumbing any process needs: participants from XML profiles (and a host's profile,
# generated), typed endpoints, the WAMS link profiles, the links emulated in the transport,
# the stop signal, DDS Security's files (checked with OpenSSL before Fast DDS loads them).
find_package(OpenSSL REQUIRED)
add_library(wadc_comm STATIC
  participant.cpp
  raw_samples.cpp
  host_profile.cpp
  link_emulation.cpp
  security.cpp
  stop_signal.cpp
  wams_profiles.cpp
)
target_include_directories(wadc_comm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wadc_comm PUBLIC wadc_core wadc_idl fastrtps fastcdr
  nlohmann_json::nlohmann_json spdlog::spdlog tinyxml2 OpenSSL::Crypto)
target_compile_definitions(wadc_comm PRIVATE WADC_QOS_DIR="${PROJECT_SOURCE_DIR}/scenarios/qos")
