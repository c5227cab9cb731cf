# SPDX-License-Identifier: MIT
# What replay_test.cmake and replay_controller_test.cmake share: included by
# both (cmake -P scripts, one CASE per CTest test). On inclusion it checks
# that -DREPLAY, -DCASE and -DWORK_DIR were given and makes WORK_DIR afresh;
# then it defines the helpers. The including script sets COLUMNS (the output
# columns, for field()) and HEADER (the expected header, for expect_success()
# without an argument) as its tool's output needs.

get_filename_component(REPLAY_SCRIPT "${CMAKE_SCRIPT_MODE_FILE}" NAME)
foreach(var REPLAY CASE WORK_DIR)  # (kinematics_test.cmake passes REPLAY as -DTOOL)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "${REPLAY_SCRIPT}: -D${var}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# ---------------------------------------------------------------------------
# Helpers

# write_input(<name> <content>): writes WORK_DIR/<name>; sets <name> to its path.
function(write_input name content)
  file(WRITE ${WORK_DIR}/${name} "${content}")
  set(${name} ${WORK_DIR}/${name} PARENT_SCOPE)
endfunction()

# replay([STDIN file] ARGS ...): runs the tool, sets rc, out, err, header and
# rows (the output lines, without the header) in the caller. stdin is an
# empty file unless STDIN is given, so that a tool waiting for input cannot
# hang the test.
function(replay)
  cmake_parse_arguments(PARSE_ARGV 0 R "" "STDIN" "ARGS")
  if(NOT R_STDIN)
    file(WRITE ${WORK_DIR}/empty "")
    set(R_STDIN ${WORK_DIR}/empty)
  endif()
  execute_process(COMMAND ${REPLAY} ${R_ARGS} INPUT_FILE ${R_STDIN}
                  RESULT_VARIABLE code OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  string(REGEX REPLACE "\n$" "" text "${stdout}")
  string(REPLACE "\n" ";" lines "${text}")
  if(lines)
    list(POP_FRONT lines first)
  endif()
  set(rc "${code}" PARENT_SCOPE)
  set(out "${stdout}" PARENT_SCOPE)
  set(err "${stderr}" PARENT_SCOPE)
  set(header "${first}" PARENT_SCOPE)
  set(rows "${lines}" PARENT_SCOPE)
endfunction()

function(fail what)
  message(FATAL_ERROR "${CASE}: ${what}\n--- exit status: ${rc}\n--- stderr:\n${err}\n--- stdout (start):\n${out}")
endfunction()

# expect_success([<header>]): exit status 0 and the header <header> (default: HEADER).
function(expect_success)
  if(ARGC GREATER 0)
    set(expected_header "${ARGV0}")
  else()
    set(expected_header "${HEADER}")
  endif()
  if(NOT rc STREQUAL "0")
    fail("expected exit status 0")
  endif()
  if(NOT header STREQUAL expected_header)
    fail("header is \"${header}\", expected \"${expected_header}\"")
  endif()
endfunction()

# expect_status(<code> <regex>...): that exit status and every regex found in stderr.
function(expect_status code)
  if(NOT rc STREQUAL "${code}")
    fail("expected exit status ${code}")
  endif()
  foreach(regex IN LISTS ARGN)
    if(NOT err MATCHES "${regex}")
      fail("stderr does not match \"${regex}\"")
    endif()
  endforeach()
endfunction()

# expect_error(<regex>...): exit status 2 (bad input) and every regex found in stderr.
function(expect_error)
  expect_status(2 ${ARGN})
endfunction()

# field(<out> <row> <column>): one field of output row <row> (0-based, after the header).
function(field out_var row column)
  list(GET rows ${row} line)
  string(REPLACE "," ";" fields "${line}")
  list(FIND COLUMNS ${column} index)
  list(GET fields ${index} value)
  set(${out_var} "${value}" PARENT_SCOPE)
endfunction()

function(expect_rows count)
  list(LENGTH rows n)
  if(NOT n EQUAL count)
    fail("${n} output rows, expected ${count}")
  endif()
endfunction()

function(expect_field row column expected)
  field(value ${row} ${column})
  if(NOT value STREQUAL expected)
    fail("row ${row} ${column} is \"${value}\", expected \"${expected}\"")
  endif()
endfunction()
