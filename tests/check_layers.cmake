cmake_minimum_required(VERSION 3.25)
# core.layers: builds each probe of tests/layer_probe.cpp. ALLOWED must build; REFUSED must
# fail, and for the reason tested: its header is not found on the layer's include path.
foreach(probe IN LISTS ALLOWED REFUSED)
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${probe}
                  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(probe IN_LIST ALLOWED)
    if(NOT code EQUAL 0)
      message(FATAL_ERROR "${probe}: a layer's own header did not build:\n${out}")
    endif()
  elseif(code EQUAL 0)
    message(FATAL_ERROR "${probe}: an include of a layer above built; the layers are not enforced")
  elseif(NOT out MATCHES "No such file or directory")
    message(FATAL_ERROR "${probe}: failed for another reason than the layering:\n${out}")
  endif()
endforeach()
list(LENGTH ALLOWED allowed)
list(LENGTH REFUSED refused)
message(STATUS "core layers enforced: ${allowed} own-layer includes built, ${refused} upward "
               "includes refused")
