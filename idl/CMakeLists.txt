# The wire types: fastddsgen generates the C++ types and their PubSubTypes at build time
# (nothing generated is kept in git). Code includes "idl/wadc.h" and "idl/wadcPubSubTypes.h".
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(WADC_IDL ${CMAKE_CURRENT_SOURCE_DIR}/wadc.idl)
set(WADC_IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/idl)
set(WADC_IDL_SOURCES ${WADC_IDL_OUT}/wadc.cxx ${WADC_IDL_OUT}/wadcPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${WADC_IDL_SOURCES} ${WADC_IDL_OUT}/wadc.h ${WADC_IDL_OUT}/wadcPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${WADC_IDL_OUT}
  COMMAND ${FASTDDSGEN} -replace -d ${WADC_IDL_OUT} ${WADC_IDL}
  DEPENDS ${WADC_IDL}
  COMMENT "fastddsgen wadc.idl"
  VERBATIM)
add_library(wadc_idl STATIC ${WADC_IDL_SOURCES})
target_include_directories(wadc_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(wadc_idl PUBLIC fastrtps fastcdr)
# Generated code: not ours to warn about.
target_compile_options(wadc_idl PRIVATE -w)
set_target_properties(wadc_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
