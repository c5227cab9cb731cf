# SPDX-License-Identifier: MIT
# Tests of arms_replay's controller options (--controller psmc, --plant mock),
# one case per CTest test, in the style of replay_test.cmake:
#
#   cmake -DREPLAY=<arms_replay> -DCASE=<name> -DWORK_DIR=<dir> -P replay_controller_test.cmake
#
# Plain CMake: if(... LESS/GREATER ...) compares decimal numbers as doubles.
cmake_minimum_required(VERSION 3.21)

set(BASE "t,cmd,phi_ref,theta_ref,velocity,acceleration,active_rows,modified,braking,status")
set(COLUMNS t cmd phi_ref theta_ref velocity acceleration active_rows modified braking status tau proxy theta)
include(${CMAKE_CURRENT_LIST_DIR}/replay_common.cmake)

# ---------------------------------------------------------------------------
# Helpers (the shared ones are in replay_common.cmake)

# The first 10 fields of every row (the trajectory modification's columns).
function(trajectory_columns out_var)
  set(result "")
  foreach(line IN LISTS rows)
    string(REGEX MATCH "^([^,]*,){9}[^,]*" prefix "${line}")
    list(APPEND result "${prefix}")
  endforeach()
  set(${out_var} "${result}" PARENT_SCOPE)
endfunction()

# A step from 0 to 0.5 rad held for 2 s (4000 rows at T = 0.5 ms), no t column.
string(REPEAT "0.5\n" 4000 held)
set(STEP "cmd\n0\n${held}")

# ---------------------------------------------------------------------------
# Cases

if(CASE STREQUAL "controller_help")
  replay(ARGS --help)
  if(NOT rc STREQUAL "0")
    fail("--help must exit 0")
  endif()
  foreach(option --controller --Tc --decimation --psmc-M --psmc-B --psmc-K --psmc-L --psmc-J --psmc-H
                 --torque-limit --hold --plant --plant-inertia --plant-viscous --plant-coulomb)
    if(NOT out MATCHES "${option} ")
      fail("--help does not mention ${option}")
    endif()
  endforeach()
  foreach(text "default: 0.00025" "default: 2" "T = Tc \\* N" "theta" "tau" "proxy" "last controller sample")
    if(NOT out MATCHES "${text}")
      fail("--help does not say \"${text}\"")
    endif()
  endforeach()

elseif(CASE STREQUAL "controller_open_loop")
  # Open loop on a recorded theta. The trajectory columns are those of the
  # plain replay (theta[0] == cmd[0], so both start at the same rest), tau
  # and proxy are appended, no theta column is added.
  write_input(input "t,theta,cmd\n0,0.25,0.25\n0.0005,0.25,0.25\n0.001,0.26,0.25\n0.0015,nan,0.25\n0.002,0.25,0.3\n")
  replay(ARGS --input ${input})
  trajectory_columns(plain)
  replay(ARGS --input ${input} --controller psmc --decimation 1)
  expect_success("${BASE},tau,proxy")
  expect_rows(5)
  trajectory_columns(with_controller)
  if(NOT plain STREQUAL with_controller)
    fail("the controller changed the trajectory columns:\n${plain}\nvs\n${with_controller}")
  endif()
  # At rest on the reference (theta == theta_ref == 0.25) the start is
  # bumpless: no torque, the proxy on the reference (control-spec.md).
  foreach(k 0 1)
    field(tau ${k} tau)
    field(proxy ${k} proxy)
    if(NOT tau STREQUAL "0" OR NOT proxy STREQUAL "0.25")
      fail("row ${k}: tau ${tau}, proxy ${proxy}; expected 0 and 0.25 at rest on the reference")
    endif()
  endforeach()
  # theta above the reference pushes down (negative torque); nan is data.
  field(tau 2 tau)
  if(NOT tau LESS 0)
    fail("row 2: theta above theta_ref gives tau ${tau}, expected < 0")
  endif()
  foreach(k 3 4)
    field(tau ${k} tau)
    if(tau MATCHES "nan|inf")
      fail("row ${k}: tau is ${tau}")
    endif()
  endforeach()
  # Decimation 2: the same rows (one per trajectory sample).
  replay(ARGS --input ${input} --controller psmc)
  expect_success("${BASE},tau,proxy")
  expect_rows(5)

elseif(CASE STREQUAL "controller_closed_loop")
  # Closed loop on the mock plant with a low torque limit (so that it
  # saturates): |tau| <= F on every row, and the joint settles on a constant
  # command. 2 s is about 100 time constants 1/w of the default gains (w = 50
  # rad/s); 1 mrad leaves room for the Coulomb friction's stiction band.
  write_input(input "${STEP}")
  replay(ARGS --input ${input})
  trajectory_columns(plain)
  replay(ARGS --input ${input} --controller psmc --plant mock --torque-limit 2.5 --plant-inertia 0.03 --summary)
  expect_success("${BASE},tau,proxy,theta")
  expect_rows(4001)
  trajectory_columns(with_controller)
  if(NOT plain STREQUAL with_controller)
    fail("the closed loop changed the trajectory columns")
  endif()
  set(saturated 0)
  foreach(line IN LISTS rows)
    string(REPLACE "," ";" fields "${line}")
    list(GET fields 10 tau)
    if(tau MATCHES "nan|inf" OR tau GREATER 2.5 OR tau LESS -2.5)
      fail("|tau| > 2.5 Nm: \"${line}\"")
    endif()
    if(tau STREQUAL "2.5" OR tau STREQUAL "-2.5")
      math(EXPR saturated "${saturated} + 1")
    endif()
  endforeach()
  if(saturated EQUAL 0)
    fail("the torque never saturated at 2.5 Nm: the case does not test the limit")
  endif()
  field(theta 4000 theta)
  if(theta LESS 0.499 OR theta GREATER 0.501)
    fail("the joint did not settle at 0.5 rad: theta = ${theta}")
  endif()
  if(NOT err MATCHES "closed loop on the mock plant" OR NOT err MATCHES "F 2.5 Nm")
    fail("--summary does not describe the controller")
  endif()

elseif(CASE STREQUAL "controller_periods")
  # T = Tc * N: a missing one follows from the two others; N defaults to 2.
  write_input(input "cmd\n0\n0\n0\n")
  replay(ARGS --input ${input} --controller psmc --plant mock --Tc 0.0005 --summary)
  expect_success("${BASE},tau,proxy,theta")
  if(NOT err MATCHES "T = 0.001 s" OR NOT err MATCHES "Tc = 0.0005 s, decimation 2")
    fail("--Tc 0.0005 alone must give T = 0.001 s, decimation 2")
  endif()
  list(GET rows 1 line)
  if(NOT line MATCHES "^0.001,")
    fail("t must be k T with T = 0.001: \"${line}\"")
  endif()
  set(cases  # arguments, then what --summary must say
      "--T 0.001" "Tc = 0.0005 s, decimation 2"
      "--T 0.001 --decimation 4" "Tc = 0.00025 s, decimation 4"
      "--T 0.001 --Tc 0.00025" "Tc = 0.00025 s, decimation 4"
      "--Tc 0.0001 --decimation 5" "T = 0.0005 s"
      "--T 0.001 --Tc 0.0005 --decimation 2" "Tc = 0.0005 s, decimation 2"
      "--decimation 1" "Tc = 0.0005 s, decimation 1"
      "" "Tc = 0.00025 s, decimation 2")
  list(LENGTH cases n)
  math(EXPR last "${n} - 1")
  foreach(i RANGE 0 ${last} 2)
    math(EXPR j "${i} + 1")
    list(GET cases ${i} shown)
    list(GET cases ${j} expected)
    separate_arguments(args UNIX_COMMAND "${shown}")
    replay(ARGS --input ${input} --controller psmc --plant mock ${args} --summary)
    if(NOT rc STREQUAL "0" OR NOT err MATCHES "${expected}")
      fail("\"${shown}\": --summary does not say \"${expected}\"")
    endif()
  endforeach()

# Errors: exit status 2, the line and field (or the options) named on stderr.
elseif(CASE STREQUAL "controller_error_theta")
  write_input(input "t,cmd,theta\n0,0.1,0.1\n0.0005,0.1,0.1\n0.001,0.1,0.1rad\n")
  replay(ARGS --input ${input} --controller psmc)
  expect_error("line 4" "\"theta\"" "0.1rad")
  write_input(empty_theta "cmd,theta\n0.1,0.1\n0.1, \n")
  replay(ARGS --input ${empty_theta} --controller psmc)
  expect_error("line 3" "\"theta\"" "empty")
elseif(CASE STREQUAL "controller_error_no_theta")
  write_input(input "cmd\n0.1\n")
  replay(ARGS --input ${input} --controller psmc)
  expect_error("line 1" "theta" "--plant mock")
elseif(CASE STREQUAL "controller_error_periods")
  replay(ARGS --controller psmc --plant mock --T 0.001 --Tc 0.00025 --decimation 2)
  expect_error("--T=0.001" "--Tc=0.00025" "--decimation=2")
  replay(ARGS --controller psmc --plant mock --T 0.001 --Tc 0.0003)
  expect_error("--T=0.001" "--Tc=" "whole number")
  replay(ARGS --controller psmc --plant mock --decimation 1.5)
  expect_error("--decimation" "1.5")
  replay(ARGS --controller psmc --plant mock --decimation 0)
  expect_error("--decimation")
  replay(ARGS --controller psmc --plant mock --Tc -1)
  expect_error("--Tc=-1")
elseif(CASE STREQUAL "controller_error_options")
  replay(ARGS --Tc 0.00025)
  expect_error("--Tc" "--controller psmc")
  replay(ARGS --controller psmc --plant-inertia 0.03)
  expect_error("--plant-inertia" "--plant mock")
  replay(ARGS --controller pid)
  expect_error("--controller" "pid")
  replay(ARGS --controller psmc --plant mock --psmc-K -1)
  expect_error("must not be negative" "--psmc-K=-1")
  replay(ARGS --controller psmc --plant mock --torque-limit 0)
  expect_error("torque limit" "--torque-limit=0")
  replay(ARGS --controller psmc --plant mock --plant-inertia 0)
  expect_error("inertia" "--plant-inertia=0")
else()
  message(FATAL_ERROR "replay_controller_test.cmake: unknown CASE \"${CASE}\"")
endif()
