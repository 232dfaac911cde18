# Fuzz targets for what the project reads from files and the network (docs/fuzzing.md):
# the case and scenario YAML, the QoS XML, the link emulation's RTPS datagram
# classification, the decoding of every wire type, the PST and MATPOWER importers and the
# C37.118.2 frame parser. Each target is one LLVMFuzzerTestOneInput. In the default build
# each links the seeded mutation driver (mutation_driver.cpp) and ctest runs a bounded
# campaign of each; with -DWADC_FUZZ=ON (clang) they link libFuzzer, everything built with
# AddressSanitizer and UBSan.
set(WADC_FUZZ_TARGETS rtps_datagram idl_samples case_yaml scenario_yaml qos_xml matlab_case
                      c37118_frames)
set(SEEDS ${CMAKE_CURRENT_BINARY_DIR}/seeds)
set(SCENARIOS ${PROJECT_SOURCE_DIR}/scenarios)

# The binary seeds are made from the wire types themselves.
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE wadc_comm wadc_c37118)

foreach(target IN LISTS WADC_FUZZ_TARGETS)
  if(WADC_FUZZ)
    add_executable(fuzz_${target} ${target}_target.cpp)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${target} ${target}_target.cpp mutation_driver.cpp)
  endif()
  target_link_libraries(fuzz_${target} PRIVATE wadc_comm wadc_c37118)
  target_compile_definitions(fuzz_${target} PRIVATE
    WADC_SCENARIOS_DIR="${SCENARIOS}" WADC_IDL_FILE="${PROJECT_SOURCE_DIR}/idl/wadc.idl")
endforeach()

# What each target starts from, each a folder (libFuzzer fuzzes folders; files it only
# runs): seeds made from the wire types at test time, copies of the shipped files, and the
# inputs that once crashed (regressions/<target>/, kept for good).
function(wadc_fuzz_seeds target)
  foreach(file IN LISTS ARGN)
    get_filename_component(parent ${file} DIRECTORY)
    get_filename_component(parent ${parent} NAME)
    get_filename_component(name ${file} NAME)
    configure_file(${file} ${SEEDS}/${target}/${parent}-${name} COPYONLY)
  endforeach()
endfunction()
wadc_fuzz_seeds(case_yaml ${SCENARIOS}/cases/ieee68.yaml)
file(GLOB scenario_seeds ${SCENARIOS}/launch/*.yaml ${SCENARIOS}/simulate/*.yaml ${SCENARIOS}/attacks/*.yaml)
wadc_fuzz_seeds(scenario_yaml ${scenario_seeds})
file(GLOB qos_seeds ${SCENARIOS}/qos/*.xml)
wadc_fuzz_seeds(qos_xml ${qos_seeds})
wadc_fuzz_seeds(matlab_case ${PROJECT_SOURCE_DIR}/tests/data/pst/data16m.m
  ${PROJECT_SOURCE_DIR}/tests/data/matpower/case9.m ${PROJECT_SOURCE_DIR}/tests/data/matpower/case39.m)
set(DICT_rtps_datagram ${CMAKE_CURRENT_SOURCE_DIR}/dict/rtps.dict)
set(DICT_idl_samples ${CMAKE_CURRENT_SOURCE_DIR}/dict/cdr.dict)
set(DICT_case_yaml ${CMAKE_CURRENT_SOURCE_DIR}/dict/yaml.dict)
set(DICT_scenario_yaml ${CMAKE_CURRENT_SOURCE_DIR}/dict/yaml.dict)
set(DICT_qos_xml ${CMAKE_CURRENT_SOURCE_DIR}/dict/xml.dict)
set(DICT_matlab_case ${CMAKE_CURRENT_SOURCE_DIR}/dict/matlab.dict)
set(DICT_c37118_frames ${CMAKE_CURRENT_SOURCE_DIR}/dict/c37118.dict)
# Mutants per target in ctest's campaign: a few thousand, a few seconds each (the YAML
# loaders solve a power flow per input, so fewer).
set(RUNS_rtps_datagram 20000)
set(RUNS_idl_samples 20000)
set(RUNS_case_yaml 2000)
set(RUNS_scenario_yaml 2000)
set(RUNS_qos_xml 3000)
set(RUNS_matlab_case 2000)
set(RUNS_c37118_frames 20000)

add_test(NAME fuzz.seeds COMMAND fuzz_make_seeds ${SEEDS})
set_tests_properties(fuzz.seeds PROPERTIES FIXTURES_SETUP fuzz_seeds)
foreach(target IN LISTS WADC_FUZZ_TARGETS)
  set(regressions)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  endif()
  set(findings ${CMAKE_CURRENT_BINARY_DIR}/findings)
  file(MAKE_DIRECTORY ${findings})
  if(WADC_FUZZ)
    # libFuzzer writes what it learns into its first corpus folder: one in the build tree.
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus/${target})
    add_test(NAME fuzz.${target}
      COMMAND fuzz_${target} -runs=${RUNS_${target}} -seed=1 -timeout=20 -dict=${DICT_${target}}
              -artifact_prefix=${findings}/ ${CMAKE_CURRENT_BINARY_DIR}/corpus/${target}
              ${SEEDS}/${target} ${regressions})
    set(passed "Done [0-9]+ runs")
  else()
    add_test(NAME fuzz.${target}
      COMMAND fuzz_${target} --runs ${RUNS_${target}} --seed 1 --timeout-s 20
              --dict ${DICT_${target}} --crash-dir ${findings} ${SEEDS}/${target} ${regressions})
    set(passed "no crash, no hang")
  endif()
  set_tests_properties(fuzz.${target} PROPERTIES PASS_REGULAR_EXPRESSION "${passed}"
    FIXTURES_REQUIRED fuzz_seeds TIMEOUT 300)
endforeach()
