# SPDX-License-Identifier: MIT
# One arms_sim run as a CTest test: -DSIM=<arms_sim> -DCASE=<case> -DWORK_DIR=<dir> [-DARGS=<;-list>].
#  CASE=run:      the run exits 0, writes summary.json with exactly the documented keys, log.csv and
#                 arms.xml, and summary.json says "passed": true.
#  CASE=bad:      ARGS are bad options: exit 2 and a message naming the problem.
#  CASE=keys:     as run, without asserting "passed" (the contract of the files only).
#  CASE=refused:  the scenario is refused (exit 1) with a message on stderr matching -DMATCH=<regex>.
set(KEYS experiment sim_time_s real_time_factor passed fell planned_distance_m distance_m
    planned_heading_change_deg heading_change_deg max_tilt_deg min_torso_height_m object_carried
    object_min_height_m rms_tracking_error_rad max_tracking_error_rad torque_saturation_fraction
    reference_limit_violations torque_limit_violations fault_bits controller_ns_median terrain progress_m)
file(REMOVE_RECURSE ${WORK_DIR})
if(CASE STREQUAL "bad")
  execute_process(COMMAND ${SIM} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc STREQUAL "2")
    message(FATAL_ERROR "expected exit 2 for '${ARGS}', got ${rc}\n${out}\n${err}")
  endif()
  if(NOT err MATCHES "arms_sim: ")
    message(FATAL_ERROR "no message on stderr for '${ARGS}': ${err}")
  endif()
  return()
endif()
if(CASE STREQUAL "refused")
  execute_process(COMMAND ${SIM} ${ARGS} --output-dir ${WORK_DIR} --no-render
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc STREQUAL "1")
    message(FATAL_ERROR "expected exit 1 (refused) for '${ARGS}', got ${rc}\n${out}\n${err}")
  endif()
  if(NOT err MATCHES "${MATCH}")
    message(FATAL_ERROR "the message does not match '${MATCH}': ${err}")
  endif()
  return()
endif()
execute_process(COMMAND ${SIM} ${ARGS} --output-dir ${WORK_DIR} --no-render
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}${err}")
if(NOT rc STREQUAL "0")
  message(FATAL_ERROR "arms_sim exited ${rc}")
endif()
foreach(f summary.json log.csv arms.xml)
  if(NOT EXISTS ${WORK_DIR}/${f})
    message(FATAL_ERROR "no ${WORK_DIR}/${f}")
  endif()
endforeach()
file(READ ${WORK_DIR}/summary.json json)
# The keys in their documented order (CMake's JSON parser sorts members: read them from the text).
string(REGEX MATCHALL "\"[a-z_]+\":" found "${json}")
string(REPLACE "\"" "" found "${found}")
string(REPLACE ":" "" found "${found}")
if(NOT found STREQUAL KEYS)
  message(FATAL_ERROR "summary.json keys are\n  ${found}\nexpected\n  ${KEYS}")
endif()
if(CASE STREQUAL "run")
  string(JSON passed GET "${json}" passed)
  if(NOT passed STREQUAL "ON")
    message(FATAL_ERROR "the run did not pass:\n${json}")
  endif()
endif()
