# Tests of the arms_replay command-line contract (examples/replay), as CMake
# scripts: tests/cli/replay_test.cmake runs one CASE per test.
set(ARMS_REPLAY_CASES
    help basic passthrough nonfinite period options demo mode error_mode
    error_malformed_cmd error_malformed_t error_empty_cmd error_missing_field error_missing_cmd_column
    error_empty_input error_unknown_option error_missing_value error_bad_value error_unknown_joint
    error_vel_max error_angle_range error_period_zero error_period_negative
    error_extra_field error_t_column error_input_directory error_header_only error_out_of_range error_nul_byte
    error_number_syntax)
foreach(case IN LISTS ARMS_REPLAY_CASES)
  add_test(NAME cli.replay.${case}
           COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:arms_replay> -DCASE=${case}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/replay/${case}
                   -DDEMO=${PROJECT_SOURCE_DIR}/examples/data/nonsmooth.csv
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.cmake)
endforeach()

# examples/exp1_joint_control: the paper's Exp. 1 on the mock plant. One test
# runs it (CSV only) into the build tree, the next judges the CSV with
# exp1_check.cpp (limits, |tau| <= F, contact, sine tracking, release).
add_executable(exp1_check exp1_check.cpp)
target_link_libraries(exp1_check PRIVATE arms::control arms_project_options)
set(ARMS_EXP1_DIR ${CMAKE_CURRENT_BINARY_DIR}/exp1)
add_test(NAME cli.exp1.run COMMAND exp1_joint_control --no-plot --output-dir ${ARMS_EXP1_DIR})
set_tests_properties(cli.exp1.run PROPERTIES FIXTURES_SETUP arms_exp1_csv)
add_test(NAME cli.exp1.check COMMAND exp1_check ${ARMS_EXP1_DIR}/exp1_joint_control.csv)
set_tests_properties(cli.exp1.check PROPERTIES FIXTURES_REQUIRED arms_exp1_csv)

# arms_replay's controller options (--controller psmc, --plant mock).
set(ARMS_REPLAY_CONTROLLER_CASES
    controller_help controller_open_loop controller_closed_loop controller_periods
    controller_error_theta controller_error_no_theta controller_error_periods controller_error_options)
foreach(case IN LISTS ARMS_REPLAY_CONTROLLER_CASES)
  add_test(NAME cli.replay.${case}
           COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:arms_replay> -DCASE=${case}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/replay/${case}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/replay_controller_test.cmake)
endforeach()

# arms_kinematics (examples/kinematics): fk/ik round trips, statuses, malformed input.
set(ARMS_KINEMATICS_CASES
    help round_trip_arm1 round_trip_arm2 round_trip_arm3 round_trip_arm4 unreachable invalid_target
    error_malformed error_field_count error_missing_column error_missing_heading error_empty_input
    error_unknown_option error_bad_arm error_missing_arm error_missing_command
    bom_and_blank_lines branch error_branch error_number error_header_only error_input_directory)
foreach(case IN LISTS ARMS_KINEMATICS_CASES)
  add_test(NAME cli.kinematics.${case}
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:arms_kinematics> -DCASE=${case}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/kinematics/${case}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/kinematics_test.cmake)
endforeach()

# arms_rt_runner (examples/rt_runner): the 2 s mock run of the contract, a bundled scenario,
# the emergency stop (SIGINT) and bad input.
set(ARMS_RT_RUNNER_CASES
    help run run_scenario estop error_duration error_duration_text error_watchdog error_backend error_unknown_option
    error_missing_value error_scenario_missing error_scenario_malformed error_duration_syntax fault_summary
    error_scenario_directory)
foreach(case IN LISTS ARMS_RT_RUNNER_CASES)
  add_test(NAME cli.rt_runner.${case}
           COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:arms_rt_runner> -DCASE=${case}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/rt_runner/${case}
                   -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/scenarios/demo.csv
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/rt_runner_test.cmake)
endforeach()
set_tests_properties(cli.rt_runner.run cli.rt_runner.run_scenario cli.rt_runner.estop PROPERTIES TIMEOUT 120)
# One real-time run at a time: each starts three SCHED_FIFO threads (where permitted) on a 2-core machine.
set_tests_properties(cli.rt_runner.run cli.rt_runner.run_scenario cli.rt_runner.estop cli.rt_runner.fault_summary
                     PROPERTIES RESOURCE_LOCK arms_rt_runner)

# arms_scenario (examples/scenario) and arms_modes (examples/modes): usage messages, option
# values, the bounded --check.
set(ARMS_SCENARIO_CASES
    missing_name help_stand_down error_cycles error_out_of_range_named error_value_syntax check_too_long
    check_directory)
foreach(case IN LISTS ARMS_SCENARIO_CASES)
  add_test(NAME cli.scenario.${case}
           COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:arms_scenario> -DCASE=${case}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/scenario/${case}
                   -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/scenarios/demo.csv
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/scenario_test.cmake)
endforeach()
foreach(case IN ITEMS help bad_argument unwritable)
  add_test(NAME cli.modes.${case}
           COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:arms_modes> -DCASE=${case}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/modes/${case}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/modes_test.cmake)
endforeach()
