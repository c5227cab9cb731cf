# arms_rt_runner: the controller on two periodic threads (4 kHz servo, 2 kHz trajectory) against a board.
# --backend mujoco (mujoco_plant.hpp) is compiled in when MuJoCo is built (examples/mujoco, ARMS_WITH_MUJOCO).
find_package(Threads REQUIRED)
add_executable(arms_rt_runner arms_rt_runner.cpp)
target_link_libraries(arms_rt_runner PRIVATE arms::control arms_drivers Threads::Threads arms_project_options)
if(TARGET arms_mujoco)
  target_link_libraries(arms_rt_runner PRIVATE arms_mujoco)
  target_compile_definitions(arms_rt_runner PRIVATE ARMS_RT_RUNNER_WITH_MUJOCO=1)
endif()

# The backend's CTest (the others are tests/cli's cli.rt_runner.*, registered before this directory
# exists): with MuJoCo a 2 s run of the bundled stand scenario, which must not fall nor trip; without
# it, the message and exit 2 of --backend mujoco.
if(ARMS_BUILD_TESTS)
  if(TARGET arms_mujoco)
    set(_case run_mujoco)
  else()
    set(_case error_backend_mujoco)
  endif()
  add_test(NAME cli.rt_runner.${_case}
           COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:arms_rt_runner> -DCASE=${_case}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/test/${_case}
                   -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/scenarios/stand_and_look.csv
                   -P ${PROJECT_SOURCE_DIR}/tests/cli/rt_runner_test.cmake)
  set_tests_properties(cli.rt_runner.${_case} PROPERTIES TIMEOUT 120 RESOURCE_LOCK arms_rt_runner)
endif()
