# The layer order of include/arms/, written down once (lowest first), and its check.
#
#   detail < qp < trajectory < control < kinematics < sim, io < robot < motion
#
# A header may include only headers of its own layer or a lower one; arms/config.hpp is below
# every layer (and every header includes it), the umbrella headers arms/<area>.hpp and
# arms/arms.hpp are above every layer. The 4 kHz servo (robot/robot_servo.hpp) must not reach a
# kinematics solver, the trajectory modification or the trajectory-side robot headers.
#
# Run: cmake -DARMS_INCLUDE_DIR=<dir holding arms/> -P cmake/layers.cmake
# Fails naming the offending header and include.

set(ARMS_LAYERS detail qp trajectory control kinematics "sim|io" robot motion)  # "a|b": one layer

# What the servo's include closure may not hold (paths under arms/): regular expressions, and the
# exceptions (plain data the servo needs).
set(ARMS_SERVO "robot/robot_servo.hpp")
set(ARMS_SERVO_FORBIDDEN "^kinematics/" "^trajectory/" "^robot/robot_trajectory\\.hpp$"
    "^robot/robot_command\\.hpp$" "^robot/robot_controller\\.hpp$")
set(ARMS_SERVO_ALLOWED "^kinematics/arm_geometry\\.hpp$" "^kinematics/geometry_error\\.hpp$"
                        "^kinematics/detail/joint_angles\\.hpp$" "^trajectory/joint_limits\\.hpp$")

if(NOT CMAKE_SCRIPT_MODE_FILE)
  return()  # included for the list only
endif()
cmake_minimum_required(VERSION 3.21)
if(NOT ARMS_INCLUDE_DIR)
  message(FATAL_ERROR "layers: set -DARMS_INCLUDE_DIR=<dir holding arms/>")
endif()

# Layer rank of a path under arms/ ("robot/robot_servo.hpp", "robot.hpp", "config.hpp").
function(arms_layer_rank path out)
  if(path STREQUAL "config.hpp")
    set(${out} -1 PARENT_SCOPE)
    return()
  endif()
  if(NOT path MATCHES "/")
    set(${out} 1000 PARENT_SCOPE)  # an umbrella header
    return()
  endif()
  string(REGEX REPLACE "/.*" "" area "${path}")
  set(rank 0)
  foreach(group IN LISTS ARMS_LAYERS)
    if(area MATCHES "^(${group})$")
      set(${out} ${rank} PARENT_SCOPE)
      return()
    endif()
    math(EXPR rank "${rank} + 1")
  endforeach()
  set(${out} "" PARENT_SCOPE)  # an area with no layer: reported by the caller
endfunction()

# The "arms/..." includes of one header, as paths under arms/.
function(arms_includes file out)
  file(STRINGS "${file}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"arms/")
  set(result "")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"arms/([^\"]+)\".*" "\\1" inc "${line}")
    list(APPEND result "${inc}")
  endforeach()
  set(${out} "${result}" PARENT_SCOPE)
endfunction()

get_filename_component(root "${ARMS_INCLUDE_DIR}/arms" ABSOLUTE)
file(GLOB_RECURSE headers RELATIVE "${root}" "${root}/*.hpp")
list(SORT headers)
set(errors "")
foreach(h IN LISTS headers)
  arms_layer_rank("${h}" rank)
  if(rank STREQUAL "")
    string(APPEND errors "  arms/${h}: its folder is in no layer (add it to ARMS_LAYERS in cmake/layers.cmake)\n")
    continue()
  endif()
  arms_includes("${root}/${h}" incs)
  if(NOT h STREQUAL "config.hpp" AND NOT "config.hpp" IN_LIST incs)
    string(APPEND errors "  arms/${h}: does not include \"arms/config.hpp\"\n")
  endif()
  foreach(inc IN LISTS incs)
    if(NOT EXISTS "${root}/${inc}")
      string(APPEND errors "  arms/${h}: includes \"arms/${inc}\", which does not exist\n")
      continue()
    endif()
    arms_layer_rank("${inc}" inc_rank)
    if(inc_rank STREQUAL "" OR inc_rank GREATER rank)
      string(APPEND errors "  arms/${h}: includes \"arms/${inc}\" from a higher layer\n")
    endif()
  endforeach()
endforeach()

# The servo's include closure.
if(EXISTS "${root}/${ARMS_SERVO}")
  set(closure "${ARMS_SERVO}")
  set(queue "${ARMS_SERVO}")
  set(via_${ARMS_SERVO} "")
  while(queue)
    list(POP_FRONT queue h)
    if(NOT EXISTS "${root}/${h}")
      continue()
    endif()
    arms_includes("${root}/${h}" incs)
    foreach(inc IN LISTS incs)
      if(NOT inc IN_LIST closure)
        list(APPEND closure "${inc}")
        list(APPEND queue "${inc}")
        set(via_${inc} "${h}")
      endif()
    endforeach()
  endwhile()
  list(SORT closure)
  set(total_lines 0)
  foreach(h IN LISTS closure)
    if(EXISTS "${root}/${h}")
      file(STRINGS "${root}/${h}" content)
      list(LENGTH content n)
      math(EXPR total_lines "${total_lines} + ${n}")
    endif()
    set(allowed FALSE)
    foreach(re IN LISTS ARMS_SERVO_ALLOWED)
      if(h MATCHES "${re}")
        set(allowed TRUE)
      endif()
    endforeach()
    if(allowed)
      continue()
    endif()
    foreach(re IN LISTS ARMS_SERVO_FORBIDDEN)
      if(h MATCHES "${re}")
        string(APPEND errors "  arms/${ARMS_SERVO}: its include closure holds \"arms/${h}\" (included by arms/${via_${h}})\n")
        break()
      endif()
    endforeach()
  endforeach()
  list(LENGTH closure count)
  message(STATUS "layers: the servo's include closure: ${count} headers, ${total_lines} lines: ${closure}")
endif()

if(errors)
  message(FATAL_ERROR "layers: the layer order (cmake/layers.cmake) is broken:\n${errors}")
endif()
list(LENGTH headers header_count)
message(STATUS "layers: ${header_count} headers follow ${ARMS_LAYERS}")
