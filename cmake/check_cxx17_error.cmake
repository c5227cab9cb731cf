# Compiles one arms_control header below C++17 and expects arms/config.hpp's #error, then at
# C++17 (with -DCHECK_CXX17=ON) and expects no error (so the message, not something else, is what
# stops C++14; the self-contained header build covers the others at C++17).
# Run: cmake -DCXX=<compiler> -DARMS_INCLUDE_DIR=<include dir> -DHEADER=arms/... -P check_cxx17_error.cmake
cmake_minimum_required(VERSION 3.21)
foreach(v CXX ARMS_INCLUDE_DIR HEADER)
  if(NOT ${v})
    message(FATAL_ERROR "check_cxx17_error: set -D${v}=...")
  endif()
endforeach()
set(extra "")
if(EIGEN_INCLUDE_DIR)
  set(extra "-isystem" "${EIGEN_INCLUDE_DIR}")
endif()
string(MAKE_C_IDENTIFIER "${HEADER}" stem)
set(source "${CMAKE_CURRENT_BINARY_DIR}/check_cxx17_error_${stem}.cpp")  # one per header: tests run in parallel
file(WRITE "${source}" "#include \"${HEADER}\"\nint main() { return 0; }\n")
execute_process(COMMAND "${CXX}" -std=c++14 -fsyntax-only -I "${ARMS_INCLUDE_DIR}" ${extra} "${source}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "${HEADER} compiled with -std=c++14: expected the C++17 #error")
endif()
if(NOT err MATCHES "arms_control requires C\\+\\+17")
  message(FATAL_ERROR "${HEADER} at -std=c++14 failed without the C++17 message:\n${err}")
endif()
# The #error must be the first diagnostic, not buried under template errors.
string(REGEX MATCH "error:[^\n]*" first "${err}")
if(NOT first MATCHES "arms_control requires C\\+\\+17")
  message(FATAL_ERROR "${HEADER} at -std=c++14: the first error is not the C++17 message: ${first}")
endif()
if(NOT CHECK_CXX17)
  message(STATUS "${HEADER}: -std=c++14 stops at \"${first}\"")
  return()
endif()
execute_process(COMMAND "${CXX}" -std=c++17 -fsyntax-only -I "${ARMS_INCLUDE_DIR}" ${extra} "${source}"
                RESULT_VARIABLE rc17 ERROR_VARIABLE err17)
if(NOT rc17 EQUAL 0)
  message(FATAL_ERROR "${HEADER} does not compile with -std=c++17:\n${err17}")
endif()
message(STATUS "${HEADER}: -std=c++14 stops at \"${first}\"; -std=c++17 compiles")
