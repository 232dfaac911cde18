# The numerical core, no DDS, in layers: each folder is one library that sees only its own
# headers and those of the layers it is built on (docs/architecture.md, "The core's layers"):
#   base         core/*.hpp: errors, seeds, the thread pool, finite differences, estimates
#   io           the case, matrix and YAML files, atomic writes, the power flow's result
#   models       the network and machine models, the nonlinear plant, disturbances
#   analysis     power flow, linearization, the linear plant, small-signal and mode estimation,
#                Riccati and Lyapunov equations
#   control      the WAMS channel, the structured gain, its closed-loop rollouts and window
#                costs, the delay compensator baseline, cyber perturbations
#   simulation   the scenario file and its closed-loop time simulation on the plant
#   learning     the risk's statistics, SGDmax and the converged designs (on control)
#   experiments  the paper's Section V: test sets, runs of a design over them, measures
#                (on simulation and learning)
# A layer's headers are reached through a folder of links made here, one per layer, that
# holds that layer's folder and nothing else; the source tree itself is on no core layer's
# include path, so an include of a layer above fails to build (test core.layers).
set(WADC_CORE_LAYERS base io models analysis control simulation learning experiments)
set(WADC_CORE_LAYER_INCLUDES ${CMAKE_CURRENT_BINARY_DIR}/layer_includes)

function(wadc_core_layer layer)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "ON;DEPENDS")
  set(target wadc_core_${layer})
  set(include_dir ${WADC_CORE_LAYER_INCLUDES}/${layer})
  file(MAKE_DIRECTORY ${include_dir}/core)
  if(layer STREQUAL "base")
    file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
    foreach(header IN LISTS headers)
      get_filename_component(name ${header} NAME)
      file(CREATE_LINK ${header} ${include_dir}/core/${name} SYMBOLIC)
    endforeach()
  else()
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${layer} ${include_dir}/core/${layer} SYMBOLIC)
  endif()
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${include_dir}>)
  foreach(lower IN LISTS ARG_ON)
    target_link_libraries(${target} PUBLIC wadc_core_${lower})
  endforeach()
  target_link_libraries(${target} PUBLIC ${ARG_DEPENDS})
endfunction()

wadc_core_layer(base DEPENDS Eigen3::Eigen fmt::fmt)
wadc_core_layer(io ON base DEPENDS yaml-cpp nlohmann_json::nlohmann_json)
wadc_core_layer(models ON io DEPENDS SUNDIALS::arkode SUNDIALS::nvecserial)
wadc_core_layer(analysis ON models)
wadc_core_layer(control ON analysis)
wadc_core_layer(simulation ON control)
wadc_core_layer(learning ON control)
wadc_core_layer(experiments ON simulation learning)

# The batched rollouts' kernel gives the same bits on every instruction set it is built for
# only without a * b + c fused into one rounding where the target has FMA (the baseline has not).
set_source_files_properties(control/rollout_kernel.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# The whole core, for the processes, the CLI and the tests, which include from the tree.
add_library(wadc_core INTERFACE)
target_include_directories(wadc_core INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(wadc_core INTERFACE wadc_core_experiments)

# Which layers each layer sees (itself and those below), for the layering test.
set(WADC_CORE_LAYERS ${WADC_CORE_LAYERS} PARENT_SCOPE)
