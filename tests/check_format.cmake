cmake_minimum_required(VERSION 3.25)
# style.clang_format: every C++ file of the source tree as the project's .clang-format
# has it (clang-format --dry-run --Werror names each line it would change).
file(GLOB_RECURSE files RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/*.cpp ${SOURCE_DIR}/*.hpp)
list(FILTER files EXCLUDE REGEX "^(build[^/]*|\\.git)/")
execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror ${files}
                WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE code ERROR_VARIABLE out)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "${out}\nnot formatted: run clang-format -i on the files above "
                      "(scripts/format.sh formats the tree)")
endif()
list(LENGTH files n)
message(STATUS "${n} C++ files formatted as .clang-format says")
