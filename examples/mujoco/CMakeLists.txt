# The whole robot in MuJoCo (docs/simulation.md): the model generator, the MuJoCo board backend,
# the experiments and the arms_sim tool.
#   ARMS_WITH_MUJOCO=AUTO (default): built when MuJoCo (Debian libmujoco-dev) is found;
#   ON: required;  OFF: never built.
set(ARMS_WITH_MUJOCO AUTO CACHE STRING "Build the MuJoCo simulation (arms_sim): AUTO, ON or OFF")
set_property(CACHE ARMS_WITH_MUJOCO PROPERTY STRINGS AUTO ON OFF)
string(TOUPPER "${ARMS_WITH_MUJOCO}" _arms_with_mujoco)
if(NOT _arms_with_mujoco MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "ARMS_WITH_MUJOCO must be AUTO, ON or OFF (is '${ARMS_WITH_MUJOCO}')")
endif()
if(_arms_with_mujoco STREQUAL "OFF")
  return()
endif()
if(_arms_with_mujoco STREQUAL "ON")
  find_package(mujoco REQUIRED)
else()
  find_package(mujoco QUIET)
endif()
if(NOT mujoco_FOUND)
  message(STATUS "arms mujoco: MuJoCo not found, arms_sim not built (Debian: libmujoco-dev libqhull-dev)")
  return()
endif()
message(STATUS "arms mujoco: MuJoCo ${mujoco_VERSION} found, building arms_sim")

# Offscreen rendering through OSMesa (Debian libosmesa6-dev), optional: without it the filmstrip is skipped.
find_library(ARMS_OSMESA_LIBRARY OSMesa)
find_path(ARMS_OSMESA_INCLUDE GL/osmesa.h)

add_library(arms_mujoco INTERFACE)
target_include_directories(arms_mujoco INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(arms_mujoco INTERFACE arms::control arms_drivers mujoco::mujoco)

set(_arms_sim_sources arms_sim.cpp)
add_executable(arms_sim ${_arms_sim_sources})
target_link_libraries(arms_sim PRIVATE arms_mujoco arms_project_options)
target_compile_definitions(arms_sim PRIVATE ARMS_SIM_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_sim.py")
if(ARMS_OSMESA_LIBRARY AND ARMS_OSMESA_INCLUDE)
  target_compile_definitions(arms_sim PRIVATE ARMS_SIM_OSMESA=1)
  target_link_libraries(arms_sim PRIVATE ${ARMS_OSMESA_LIBRARY})
endif()

if(ARMS_BUILD_TESTS AND TARGET arms_test_support)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(mujoco_test_model tests/test_model.cpp tests/test_terrain.cpp tests/test_blocks.cpp
                                 tests/test_crawl_feedback.cpp)
  target_link_libraries(mujoco_test_model PRIVATE arms_mujoco arms_test_support)
  # One translation unit for the four files: each includes the experiments' inline planning code
  # (exp5.hpp, experiments.hpp, terrain.hpp), which four translation units compiled and optimised four
  # times (compile time, one core: Release 41 s instead of 69 s; ASan + UBSan 120 s instead of 211 s).
  set_target_properties(mujoco_test_model PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  if(ARMS_SANITIZE)  # the closed-loop run in the model test is skipped there, as the sim tests are
    target_compile_definitions(mujoco_test_model PRIVATE ARMS_SANITIZED_BUILD=1)
  endif()
  gtest_discover_tests(mujoco_test_model TEST_PREFIX "mujoco." DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
  include(${CMAKE_CURRENT_SOURCE_DIR}/tests/sim_tests.cmake)
endif()
