cmake_minimum_required(VERSION 3.25)
project(wadc_dds VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

# -DWADC_FUZZ=ON (with clang++): the fuzz targets on libFuzzer and the libraries they test
# built with AddressSanitizer and UBSan; only those are built (docs/fuzzing.md). Off, the
# same targets run on a seeded mutation driver in ctest.
option(WADC_FUZZ "Build the fuzz targets with libFuzzer, ASan and UBSan (clang)" OFF)
if(WADC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WADC_FUZZ needs clang: cmake -DCMAKE_CXX_COMPILER=clang++ -DWADC_FUZZ=ON")
  endif()
  add_compile_options(-g -fno-omit-frame-pointer -fsanitize=address,undefined
                      -fno-sanitize-recover=all -fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(fastcdr REQUIRED)

# Every program in one folder, so `wadc launch` finds the processes beside itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

enable_testing()

add_subdirectory(core)
add_subdirectory(idl)
add_subdirectory(comm)
add_subdirectory(c37118)
if(NOT WADC_FUZZ)
  add_subdirectory(process)
  add_subdirectory(cli)
  add_subdirectory(grid_sim)
  add_subdirectory(agent)
  add_subdirectory(pmu_gateway)
  add_subdirectory(trainer)
  add_subdirectory(scenario_worker)
  add_subdirectory(tests)
  add_subdirectory(bench)
endif()
add_subdirectory(fuzz)
