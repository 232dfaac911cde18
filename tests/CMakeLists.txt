find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(wadc_core_tests
  case_test.cpp
  case_import_test.cpp
  coherency_test.cpp
  power_flow_test.cpp
  linear_model_test.cpp
  small_signal_test.cpp
  plant_test.cpp
  scenario_test.cpp
  riccati_test.cpp
  learning_test.cpp
  rollout_batch_test.cpp
  mode_estimate_test.cpp
  design_test.cpp
  experiments_test.cpp
  atomic_file_test.cpp
  wams_attack_test.cpp
)
target_link_libraries(wadc_core_tests PRIVATE wadc_core GTest::gtest_main)
target_compile_definitions(wadc_core_tests PRIVATE
  WADC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(wadc_core_tests DISCOVERY_TIMEOUT 60)

# style.clang_format: the tree formatted as .clang-format says (Debian's clang-format).
find_program(CLANG_FORMAT NAMES clang-format clang-format-14 REQUIRED)
add_test(NAME style.clang_format
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCLANG_FORMAT=${CLANG_FORMAT}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake)

# core.layers: one header of each layer included from every layer; it builds where the
# layer is built on the header's layer (core/CMakeLists.txt) and fails elsewhere.
set(WADC_LAYER_HEADER_base core/error.hpp)
set(WADC_LAYER_HEADER_io core/io/case.hpp)
set(WADC_LAYER_HEADER_models core/models/plant.hpp)
set(WADC_LAYER_HEADER_analysis core/analysis/riccati.hpp)
set(WADC_LAYER_HEADER_control core/control/wams_channel.hpp)
set(WADC_LAYER_HEADER_simulation core/simulation/scenario.hpp)
set(WADC_LAYER_HEADER_learning core/learning/sgdmax.hpp)
set(WADC_LAYER_HEADER_experiments core/experiments/test_sets.hpp)
set(allowed_probes "")
set(refused_probes "")
foreach(layer IN LISTS WADC_CORE_LAYERS)
  foreach(other IN LISTS WADC_CORE_LAYERS)
    set(probe layer_probe_${layer}_includes_${other})
    add_library(${probe} OBJECT EXCLUDE_FROM_ALL layer_probe.cpp)
    target_link_libraries(${probe} PRIVATE wadc_core_${layer})
    target_compile_definitions(${probe} PRIVATE
      WADC_PROBE_HEADER="${WADC_LAYER_HEADER_${other}}")
    if(other STREQUAL layer)
      list(APPEND allowed_probes ${probe})
    else()
      # Whether `layer` is built on `other`, directly or through the layers between.
      set(reaches OFF)
      set(frontier wadc_core_${layer})
      while(frontier)
        list(POP_FRONT frontier current)
        get_target_property(below ${current} INTERFACE_LINK_LIBRARIES)
        foreach(lib IN LISTS below)
          if(lib STREQUAL "wadc_core_${other}")
            set(reaches ON)
          elseif(lib MATCHES "^wadc_core_")
            list(APPEND frontier ${lib})
          endif()
        endforeach()
      endwhile()
      if(NOT reaches)
        list(APPEND refused_probes ${probe})
      endif()
    endif()
  endforeach()
endforeach()
add_test(NAME core.layers
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} "-DALLOWED=${allowed_probes}"
          "-DREFUSED=${refused_probes}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(core.layers PROPERTIES RUN_SERIAL TRUE)

# What and when an agent's actuator commands, and which links it waits for, step by step:
# a test binary that links no DDS.
add_executable(wadc_actuator_tests actuator_test.cpp)
target_link_libraries(wadc_actuator_tests PRIVATE wadc_actuator GTest::gtest_main)
gtest_discover_tests(wadc_actuator_tests DISCOVERY_TIMEOUT 60)

# What a sweep and its scenario workers put on the wire: no DDS runs, only its types.
add_executable(wadc_run_wire_tests run_wire_test.cpp)
target_link_libraries(wadc_run_wire_tests PRIVATE wadc_scenario_worker GTest::gtest_main)
target_compile_definitions(wadc_run_wire_tests PRIVATE WADC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(wadc_run_wire_tests DISCOVERY_TIMEOUT 60)

# The worker pool of the trainer's and the sweep's services (process/worker_pool.hpp),
# driven by a fake link and a fake clock: no DDS, no waiting.
add_executable(wadc_worker_pool_tests worker_pool_test.cpp)
target_link_libraries(wadc_worker_pool_tests PRIVATE wadc_process GTest::gtest_main)
gtest_discover_tests(wadc_worker_pool_tests DISCOVERY_TIMEOUT 60)

# What a process admits from a topic against who owns it (process/payload_checks.hpp): no
# DDS runs. The rogue participant of launch.payload_checks, built for the tests only.
add_executable(wadc_payload_checks_tests payload_checks_test.cpp)
target_link_libraries(wadc_payload_checks_tests PRIVATE wadc_process GTest::gtest_main)
target_compile_definitions(wadc_payload_checks_tests PRIVATE WADC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(wadc_payload_checks_tests DISCOVERY_TIMEOUT 60)
add_executable(rogue_publisher rogue_publisher.cpp)
target_link_libraries(rogue_publisher PRIVATE wadc_process)

# What a process does with bytes from the network that are no sample: no DDS runs, only
# the wire types (comm/wire_types.hpp) and the link emulation's datagram classification.
add_executable(wadc_wire_tests wire_types_test.cpp link_emulation_test.cpp)
target_link_libraries(wadc_wire_tests PRIVATE wadc_comm GTest::gtest_main)
gtest_discover_tests(wadc_wire_tests DISCOVERY_TIMEOUT 60)

# The C37.118.2 codec (c37118/): no sockets, no DDS.
add_executable(wadc_c37118_tests c37118_test.cpp)
target_link_libraries(wadc_c37118_tests PRIVATE wadc_c37118 GTest::gtest_main)
gtest_discover_tests(wadc_c37118_tests DISCOVERY_TIMEOUT 60)
# The gateway's stations and their steps (pmu_gateway/pmu_stations.hpp), one stream's TCP
# server on the loopback answering commands: no DDS.
add_executable(wadc_pmu_stations_tests pmu_stations_test.cpp)
target_link_libraries(wadc_pmu_stations_tests PRIVATE wadc_pmu_stations GTest::gtest_main)
target_compile_definitions(wadc_pmu_stations_tests PRIVATE WADC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(wadc_pmu_stations_tests DISCOVERY_TIMEOUT 60)

# What the launch's summary reads of the agents' reports, and a report it cannot read;
# the warning of a plain run across hosts.
add_executable(wadc_cli_tests run_summary_test.cpp launch_warning_test.cpp study_file_test.cpp)
target_link_libraries(wadc_cli_tests PRIVATE wadc_commands GTest::gtest_main)
gtest_discover_tests(wadc_cli_tests DISCOVERY_TIMEOUT 60)

# The wadc command end to end: JSON output, and a clear error for bad input.
set(IEEE68 ${PROJECT_SOURCE_DIR}/scenarios/cases/ieee68.yaml)
add_test(NAME cli.outputs
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_checks.py $<TARGET_FILE:wadc>
          ${IEEE68} ${CMAKE_CURRENT_BINARY_DIR}/cli_outputs)
set_tests_properties(cli.outputs PROPERTIES PASS_REGULAR_EXPRESSION "cli checks passed")
add_test(NAME cli.bad_scenario_names_file_and_field
  COMMAND wadc simulate ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_scenario.yaml --out bad_run)
set_tests_properties(cli.bad_scenario_names_file_and_field PROPERTIES
  PASS_REGULAR_EXPRESSION "bad_scenario.yaml: disturbances\\[0\\]\\.generator: unknown generator 'G17'")

# `wadc import`: a bad PST file named by file, line, matrix, row, column and field; a
# MATPOWER case's generators (no dynamic data) refused by the dynamic commands by name.
add_test(NAME cli.import_bad_pst_names_line_and_field
  COMMAND wadc import pst ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_pst_bus_type.m --out bad.yaml)
set_tests_properties(cli.import_bad_pst_names_line_and_field PROPERTIES PASS_REGULAR_EXPRESSION
  "bad_pst_bus_type.m:4: bus row 2 column 10 \\(bus type\\): expected 1 \\(swing\\)")
add_test(NAME cli.import_matpower
  COMMAND wadc import matpower ${CMAKE_CURRENT_SOURCE_DIR}/data/matpower/case39.m
          --out ${CMAKE_CURRENT_BINARY_DIR}/case39.yaml)
set_tests_properties(cli.import_matpower PROPERTIES FIXTURES_SETUP imported_case39
  PASS_REGULAR_EXPRESSION "39 buses, 46 branches, 10 generators \\(10 without dynamic data\\)")
add_test(NAME cli.linearize_refuses_machines_without_data
  COMMAND wadc linearize ${CMAKE_CURRENT_BINARY_DIR}/case39.yaml --out case39_linear)
set_tests_properties(cli.linearize_refuses_machines_without_data PROPERTIES
  FIXTURES_REQUIRED imported_case39
  PASS_REGULAR_EXPRESSION "G1 \\(bus 30\\).*G10 \\(bus 39\\) have no dynamic data.*--dynamics")

# `wadc shm-clean` (and every launch's end) removes dead participants' ports and segments
# from /dev/shm and keeps those a live process holds.
add_test(NAME cli.shm_clean
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/shm_clean_checks.py $<TARGET_FILE:wadc>)
set_tests_properties(cli.shm_clean PROPERTIES PASS_REGULAR_EXPRESSION "shm clean checks passed"
  RESOURCE_LOCK dds)

# A killed `wadc` leaves each result whole (the old file or the new one): `wadc simulate`
# SIGKILLed at random moments, mostly while it writes.
add_test(NAME results.atomic_under_kill
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/atomic_write_checks.py $<TARGET_FILE:wadc>
          ${PROJECT_SOURCE_DIR}/scenarios/simulate/fault.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/atomic_writes 20 1)
set_tests_properties(results.atomic_under_kill PROPERTIES
  PASS_REGULAR_EXPRESSION "atomic write checks passed" TIMEOUT 600)

# The distributed runtime: 9 DDS processes in lockstep equal the in-process simulator, leave
# nothing behind; bad launch input is rejected before any process starts. DDS tests take
# the "dds" lock: each owns its domain, but they share the machine's 2 cores.
add_test(NAME launch.equivalence
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/launch_checks.py $<TARGET_FILE:wadc>
          ${PROJECT_SOURCE_DIR}/scenarios/launch/equivalence.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/launch_equivalence 41)
set_tests_properties(launch.equivalence PROPERTIES PASS_REGULAR_EXPRESSION "launch checks passed"
  RESOURCE_LOCK dds TIMEOUT 900)
foreach(bad IN ITEMS not_xml negative_delay unknown_link process_count emulated_lockstep topics_missing
                outside_pattern hosts_unknown_process hosts_process_missing lockstep_unknown)
  add_test(NAME launch.rejects_${bad}
    COMMAND wadc launch ${CMAKE_CURRENT_SOURCE_DIR}/data/launch_${bad}.yaml
            --out ${CMAKE_CURRENT_BINARY_DIR}/launch_${bad})
endforeach()
set_tests_properties(launch.rejects_not_xml PROPERTIES
  PASS_REGULAR_EXPRESSION "launch_not_xml.yaml: channel.qos: .*not_xml.xml: not a Fast DDS XML profile")
set_tests_properties(launch.rejects_negative_delay PROPERTIES
  PASS_REGULAR_EXPRESSION "negative_delay.xml: data_writer profile 'wams/pmu': wadc.channel.delay_min_s: expected a delay")
set_tests_properties(launch.rejects_unknown_link PROPERTIES
  PASS_REGULAR_EXPRESSION "unknown_link.xml: data_writer profile 'wams/pmu/G17': the link names no generator")
set_tests_properties(launch.rejects_emulated_lockstep PROPERTIES
  PASS_REGULAR_EXPRESSION "launch_emulated_lockstep.yaml: launch.mode: the participant profile emulates the links in the transport")
set_tests_properties(launch.rejects_topics_missing PROPERTIES
  PASS_REGULAR_EXPRESSION "topics_no_command_writer.xml: no data_writer profile 'wadc/control/command'")
set_tests_properties(launch.rejects_outside_pattern PROPERTIES
  PASS_REGULAR_EXPRESSION "gain_outside_pattern.csv: the gain of G14.dV \\(row 14\\) uses G1 of area 1, which area 3 does not communicate with")
set_tests_properties(launch.rejects_hosts_unknown_process PROPERTIES
  PASS_REGULAR_EXPRESSION "launch_hosts_unknown_process.yaml: launch.hosts\\[1\\].processes\\[5\\]: unknown process 'area-6'")
set_tests_properties(launch.rejects_hosts_process_missing PROPERTIES
  PASS_REGULAR_EXPRESSION "launch_hosts_process_missing.yaml: launch.hosts: no host runs area-4, area-5")
add_test(NAME launch.rejects_unknown_host
  COMMAND wadc launch ${CMAKE_CURRENT_SOURCE_DIR}/data/launch_hosts.yaml
          --out ${CMAKE_CURRENT_BINARY_DIR}/launch_unknown_host --host nowhere)
set_tests_properties(launch.rejects_unknown_host PROPERTIES
  PASS_REGULAR_EXPRESSION "launch_hosts.yaml: launch.hosts: no host 'nowhere' \\(hosts: grid, areas\\)")
set_tests_properties(launch.rejects_lockstep_unknown PROPERTIES
  PASS_REGULAR_EXPRESSION "launch_lockstep_unknown.yaml: launch.lockstep: expected strict or deadline")
set_tests_properties(launch.rejects_process_count PROPERTIES
  PASS_REGULAR_EXPRESSION "launch.processes.area_agents: expected 5 \\(one per area of the case\\), got 4")
add_test(NAME launch.agent_fault
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fault_checks.py $<TARGET_FILE:wadc>
          $<TARGET_FILE:area_agent> ${PROJECT_SOURCE_DIR}/scenarios/launch/agent_fault.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/launch_agent_fault 42)
set_tests_properties(launch.agent_fault PROPERTIES PASS_REGULAR_EXPRESSION "fault checks passed"
  RESOURCE_LOCK dds TIMEOUT 900)
# The same kill under `launch.lockstep: deadline`: the dead agent's node gets the fail-safe.
add_test(NAME launch.agent_fault_deadline
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fault_checks.py $<TARGET_FILE:wadc>
          $<TARGET_FILE:area_agent> ${PROJECT_SOURCE_DIR}/scenarios/launch/agent_fault.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/launch_agent_fault_deadline 98 deadline)
set_tests_properties(launch.agent_fault_deadline PROPERTIES
  PASS_REGULAR_EXPRESSION "fault checks passed" RESOURCE_LOCK dds TIMEOUT 900)
# Strict lockstep beside a busy loop, a 1 ms command deadline: equal to simulate, nothing
# dropped; the deadline mode's summary says whether it stayed equivalent.
add_test(NAME launch.strict_under_load
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/strict_lockstep_checks.py $<TARGET_FILE:wadc>
          ${PROJECT_SOURCE_DIR}/scenarios/launch/equivalence.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/launch_strict_under_load 96)
set_tests_properties(launch.strict_under_load PROPERTIES
  PASS_REGULAR_EXPRESSION "strict lockstep checks passed" RESOURCE_LOCK dds TIMEOUT 300)
# An attack on the WAMS (scenario section `attacks`) is applied where the network is, at
# each receiver's link model: over DDS the same trajectory as in one process.
add_test(NAME launch.attack_equivalence
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/attack_launch_checks.py $<TARGET_FILE:wadc>
          ${PROJECT_SOURCE_DIR}/scenarios/attacks/attack-replay.yaml ${CMAKE_CURRENT_BINARY_DIR}/launch_attack 73)
set_tests_properties(launch.attack_equivalence PROPERTIES PASS_REGULAR_EXPRESSION "attack launch checks passed"
  RESOURCE_LOCK dds TIMEOUT 600)
# A rogue participant's bogus samples (tests/rogue_publisher.cpp) move a plain run with the
# payload checks off, are refused and counted with them on; impersonation passes them.
add_test(NAME launch.payload_checks
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/payload_launch_checks.py $<TARGET_FILE:wadc>
          $<TARGET_FILE:rogue_publisher> ${PROJECT_SOURCE_DIR}/scenarios/launch/equivalence.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/launch_payload_checks 81)
set_tests_properties(launch.payload_checks PROPERTIES PASS_REGULAR_EXPRESSION "payload launch checks passed"
  RESOURCE_LOCK dds TIMEOUT 300)

# A soak: agents killed at random steps and started again, lockstep and realtime as a
# seeded draw says; every run ends whole (tests/soak_checks.py; longer: more ROUNDS).
add_test(NAME launch.soak
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/soak_checks.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
          ${CMAKE_CURRENT_BINARY_DIR}/launch_soak 71 3 1)
set_tests_properties(launch.soak PROPERTIES PASS_REGULAR_EXPRESSION "soak checks passed"
  RESOURCE_LOCK dds TIMEOUT 900)
add_test(NAME launch.realtime
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/realtime_checks.py $<TARGET_FILE:wadc>
          ${PROJECT_SOURCE_DIR}/scenarios/launch/realtime.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/launch_realtime 43)
set_tests_properties(launch.realtime PROPERTIES PASS_REGULAR_EXPRESSION "realtime checks passed"
  RESOURCE_LOCK dds TIMEOUT 600)
# The gateway's C37.118.2 streams of a 2 s lockstep launch, float and int16, decoded by
# tshark's synchrophasor dissector against the run's trajectory (skipped without tshark),
# and the float stream read back by `pmu_gateway --connect` onto DDS domain 89.
add_executable(pmu_frame_recorder pmu_frame_recorder.cpp)
target_link_libraries(pmu_frame_recorder PRIVATE wadc_comm)
add_test(NAME launch.c37118
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/c37118_checks.py $<TARGET_FILE:wadc>
          ${PROJECT_SOURCE_DIR}/scenarios/launch/c37118.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/launch_c37118 88 89 $<TARGET_FILE:pmu_frame_recorder>)
set_tests_properties(launch.c37118 PROPERTIES PASS_REGULAR_EXPRESSION "c37118 checks passed"
  SKIP_RETURN_CODE 77 RESOURCE_LOCK dds TIMEOUT 300)
# Record and replay (docs/record-replay.md): a 1 s lockstep launch recorded on domain 90,
# replayed to fresh agents on domain 91 with their commands equal to the recorded ones bit
# for bit; the export's CSVs; bad recordings refused.
add_test(NAME launch.record_replay
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/record_checks.py $<TARGET_FILE:wadc>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/record_lockstep.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/launch_record_replay 90 91)
set_tests_properties(launch.record_replay PROPERTIES PASS_REGULAR_EXPRESSION "record checks passed"
  RESOURCE_LOCK dds TIMEOUT 300)
# A wait time (sample_checks.max_age_s) in realtime with the links' delays in the
# transport: the agents refuse, by their own clocks, the samples of the links slower than it.
add_test(NAME launch.wait_time
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/wait_time_checks.py $<TARGET_FILE:wadc>
          ${PROJECT_SOURCE_DIR}/scenarios/launch/realtime-emulated-links.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/launch_wait_time 47)
set_tests_properties(launch.wait_time PROPERTIES PASS_REGULAR_EXPRESSION "wait time checks passed"
  RESOURCE_LOCK dds TIMEOUT 300)

# SGDmax with its M rollouts per iteration answered by `trainer worker` processes over DDS
# ends with the K of in-process training, to the last digit, also when workers leave.
add_test(NAME train.workers_over_dds
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/train_workers_checks.py
          $<TARGET_FILE:trainer> ${PROJECT_SOURCE_DIR}/scenarios/train/paper/vsc-risk.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/train_workers 44)
set_tests_properties(train.workers_over_dds PROPERTIES PASS_REGULAR_EXPRESSION "train workers checks passed"
  RESOURCE_LOCK dds TIMEOUT 600)

# The experiment across 6 network namespaces joined by a bridge (grid_sim and the VSC agents
# on one host, an area agent on each other), realtime, the WAMS links' delays emulated in
# each receiver's transport: sample transport times follow the configured delays. Skips
# where namespaces cannot be made (no root, no iproute2).
add_test(NAME launch.across_namespaces
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/netns_checks.py
          ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR}/scenarios/launch/realtime.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/across_namespaces 46)
set_tests_properties(launch.across_namespaces PROPERTIES
  PASS_REGULAR_EXPRESSION "across namespaces checks passed" SKIP_RETURN_CODE 77
  SKIP_REGULAR_EXPRESSION "SKIP: cannot make network namespaces"
  RESOURCE_LOCK dds TIMEOUT 600)

# wadc launch with a train section: statistics rollouts of the linear plant over DDS (equal
# to wadc simulate's), SGDmax with 2 trainer workers on those statistics, the run with the
# trained gain.
add_test(NAME launch.train
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/train_launch_checks.py $<TARGET_FILE:wadc>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/launch_train 45)
set_tests_properties(launch.train PROPERTIES PASS_REGULAR_EXPRESSION "train launch checks passed"
  RESOURCE_LOCK dds TIMEOUT 900)

# The design table's delay margins: `wadc margin`'s linear test against the delay-lifted
# system's eigenvalues (numpy), and the delay system against wadc simulate of the linear plant.
add_test(NAME tools.delay_margin
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/design_table_checks.py $<TARGET_FILE:wadc>
          ${CMAKE_CURRENT_BINARY_DIR}/design_table_checks)
set_tests_properties(tools.delay_margin PROPERTIES PASS_REGULAR_EXPRESSION "design table checks passed"
  TIMEOUT 600)

# Section V: `wadc reproduce` end to end on 2 scenarios per set (outputs, resume, a test
# scenario rerun by `wadc simulate`), and the report's figures and claim verdicts.
add_test(NAME reproduce.small
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_checks.py $<TARGET_FILE:wadc>
          ${CMAKE_CURRENT_BINARY_DIR}/reproduce_small)
set_tests_properties(reproduce.small PROPERTIES PASS_REGULAR_EXPRESSION "reproduce checks passed"
  TIMEOUT 600)
add_test(NAME reproduce.over_dds
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_checks.py $<TARGET_FILE:wadc>
          ${CMAKE_CURRENT_BINARY_DIR}/reproduce_over_dds 57)
set_tests_properties(reproduce.over_dds PROPERTIES PASS_REGULAR_EXPRESSION "reproduce checks passed"
  RESOURCE_LOCK dds TIMEOUT 600)
# The sweeps on 2 scenario workers over DDS (wadc reproduce --workers 2) give the in-process
# tables, also when one worker is killed in mid-sweep; the in-process run, a fixture, once.
set(REPRODUCE_BASELINE ${CMAKE_CURRENT_BINARY_DIR}/reproduce_workers_baseline)
add_test(NAME reproduce.workers_baseline
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_workers_checks.py $<TARGET_FILE:wadc>
          ${REPRODUCE_BASELINE} baseline)
set_tests_properties(reproduce.workers_baseline PROPERTIES FIXTURES_SETUP reproduce_baseline
  PASS_REGULAR_EXPRESSION "reproduce workers checks passed" TIMEOUT 300)
add_test(NAME reproduce.workers_equal_in_process
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_workers_checks.py $<TARGET_FILE:wadc>
          ${REPRODUCE_BASELINE} ${CMAKE_CURRENT_BINARY_DIR}/reproduce_workers 58)
add_test(NAME reproduce.worker_killed_mid_sweep
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_workers_checks.py $<TARGET_FILE:wadc>
          ${REPRODUCE_BASELINE} ${CMAKE_CURRENT_BINARY_DIR}/reproduce_worker_killed 59 kill)
set_tests_properties(reproduce.workers_equal_in_process reproduce.worker_killed_mid_sweep PROPERTIES
  FIXTURES_REQUIRED reproduce_baseline PASS_REGULAR_EXPRESSION "reproduce workers checks passed"
  RESOURCE_LOCK dds TIMEOUT 300)
add_test(NAME reproduce.rejects_a_gains_folder_without_the_designs
  COMMAND wadc reproduce --gains ${CMAKE_CURRENT_SOURCE_DIR}/data --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_bad_gains)
set_tests_properties(reproduce.rejects_a_gains_folder_without_the_designs PROPERTIES
  PASS_REGULAR_EXPRESSION "--gains .*tests/data: no gain of design SG \\(expected .*tests/data/sg.csv\\)")
add_test(NAME tools.section5_report
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/section5_report_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.section5_report PROPERTIES TIMEOUT 120)

# Rc of the four shipped gains by its definition against the quadratic form `wadc evaluate`
# prints: heavy (some 12 s and 2 threads per gain), so a binary of its own.
add_executable(wadc_design_risk_tests shipped_design_risk_test.cpp)
target_link_libraries(wadc_design_risk_tests PRIVATE wadc_core GTest::gtest_main)
target_compile_definitions(wadc_design_risk_tests PRIVATE
  WADC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(wadc_design_risk_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 PROCESSORS 2)

# The linear delay margin (argument principle) against the delay-lifted system's eigenvalues:
# a delayed integrator's closed form, a small system, and the 68-bus design model with the
# shipped VSC gain (lifted matrices up to some 1400 states: a binary of its own).
add_executable(wadc_delay_margin_tests delay_margin_test.cpp)
target_link_libraries(wadc_delay_margin_tests PRIVATE wadc_core GTest::gtest_main)
target_compile_definitions(wadc_delay_margin_tests PRIVATE
  WADC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(wadc_delay_margin_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# DDS Security (docs/security.md): two folders of `wadc security init` for one scenario, the
# same identities under two CAs (a fixture); participants of the other CA or without
# security never match the secure ones, access control refuses the writers a role has no
# right to, bad files are named; a secure lockstep run equals the plain one. Domains 61-68.
set(SECURITY_DIR ${CMAKE_CURRENT_BINARY_DIR}/security)
add_test(NAME security.folders
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/security_folders.py $<TARGET_FILE:wadc>
          ${PROJECT_SOURCE_DIR}/scenarios/launch/equivalence.yaml ${SECURITY_DIR})
set_tests_properties(security.folders PROPERTIES FIXTURES_SETUP security_folders
  PASS_REGULAR_EXPRESSION "security folders made" TIMEOUT 120)
add_executable(wadc_security_tests security_test.cpp)
target_link_libraries(wadc_security_tests PRIVATE wadc_comm GTest::gtest_main)
target_compile_definitions(wadc_security_tests PRIVATE WADC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WADC_SECURITY_DIR="${SECURITY_DIR}/project" WADC_ROGUE_DIR="${SECURITY_DIR}/rogue")
gtest_discover_tests(wadc_security_tests DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED security_folders RESOURCE_LOCK dds TIMEOUT 120)
add_test(NAME launch.secure_equivalence
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/secure_launch_checks.py $<TARGET_FILE:wadc>
          ${PROJECT_SOURCE_DIR}/scenarios/launch/equivalence.yaml ${SECURITY_DIR}/project
          ${CMAKE_CURRENT_BINARY_DIR}/launch_secure 67 68)
set_tests_properties(launch.secure_equivalence PROPERTIES FIXTURES_REQUIRED security_folders
  PASS_REGULAR_EXPRESSION "secure launch checks passed" RESOURCE_LOCK dds TIMEOUT 900)
# Rogues of no identity and of the other CA never match a secure run: it equals simulate.
add_test(NAME launch.payload_checks_secure
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/payload_launch_checks.py $<TARGET_FILE:wadc>
          $<TARGET_FILE:rogue_publisher> ${PROJECT_SOURCE_DIR}/scenarios/launch/equivalence.yaml
          ${CMAKE_CURRENT_BINARY_DIR}/launch_payload_checks_secure 82 ${SECURITY_DIR}/project
          ${SECURITY_DIR}/rogue)
set_tests_properties(launch.payload_checks_secure PROPERTIES FIXTURES_REQUIRED security_folders
  PASS_REGULAR_EXPRESSION "payload launch checks passed" RESOURCE_LOCK dds TIMEOUT 300)
add_test(NAME launch.secure_rejects_a_folder_without_its_files
  COMMAND wadc launch ${PROJECT_SOURCE_DIR}/scenarios/launch/equivalence.yaml
          --out ${CMAKE_CURRENT_BINARY_DIR}/launch_secure_missing --secure ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(launch.secure_rejects_a_folder_without_its_files PROPERTIES
  PASS_REGULAR_EXPRESSION "tests/data/ca.cert.pem: missing: expected a file here")
