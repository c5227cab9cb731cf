# SPDX-License-Identifier: MIT
# arms_rt_runner's command-line contract (examples/rt_runner), one CASE per
# CTest test: -DREPLAY=<arms_rt_runner> -DCASE=<case> -DWORK_DIR=<dir>
# -DSCENARIO=<a bundled scenario file>. No latency thresholds: CI machines are
# virtual; the runs check that the statistics are printed and the log written.
include(${CMAKE_CURRENT_LIST_DIR}/replay_common.cmake)

# The runs' watchdog timeout, ms. Not a latency threshold either: on this project's 2-core
# virtual machine, with another test beside it, the servo thread was once descheduled for 26 ms,
# which a 20 ms watchdog turned into a trip (exit 1, `stopped: watchdog timeout`). The trip
# itself is tested by drivers' test_watchdog.
set(WATCHDOG_MS 100)

set(MOTORS theta11 theta12 theta13 theta21 theta22 theta23 theta31 theta32 theta33 theta41 theta42 theta_w)
set(LOG_HEADER "t,seq,board")
foreach(m IN LISTS MOTORS)
  string(APPEND LOG_HEADER ",${m}_ref,${m},${m}_tau,${m}_fault")
endforeach()

# expect_run(<log> <min rows>): exit 0, both threads' statistics, the log's header and rows.
function(expect_run log min_rows)
  if(NOT rc STREQUAL "0")
    fail("expected exit status 0")
  endif()
  foreach(regex "thread +rate_hz +periods +overruns +skipped +min_us +median_us +p99_us +max_us"
                "\nservo +4000 +[0-9]+ +[0-9]+ +[0-9]+ +[-0-9.]+ +[-0-9.]+ +[-0-9.]+ +[-0-9.]+"
                "\ntrajectory +2000 +[0-9]+ +[0-9]+ +[0-9]+ +[-0-9.]+ +[-0-9.]+ +[-0-9.]+ +[-0-9.]+"
                "log: ")
    if(NOT out MATCHES "${regex}")
      fail("stdout does not match \"${regex}\"")
    endif()
  endforeach()
  # The fault summary: per motor and bit, the count and the first time; "faults: none" otherwise.
  if(NOT out MATCHES "\nfaults: none\n" AND NOT out MATCHES
     "\nfaults [(]servo samples with the bit set, of [0-9]+; robot::fault[)]:\n(  theta[0-9w_]+ +[a-z_]+ +[0-9]+ [(] *[0-9.]+ %[)], first at [0-9.]+ s\n)+log: ")
    fail("no fault summary")
  endif()
  if(NOT EXISTS ${log})
    fail("no log ${log}")
  endif()
  file(STRINGS ${log} lines)
  list(LENGTH lines n)
  list(GET lines 0 first)
  if(NOT first STREQUAL LOG_HEADER)
    fail("log header is \"${first}\"")
  endif()
  math(EXPR rows "${n} - 1")
  if(rows LESS ${min_rows})
    fail("log has ${rows} rows, expected at least ${min_rows}")
  endif()
  # Every row has 3 + 12 x 4 fields and no NaN.
  list(GET lines 1 row)
  string(REPLACE "," ";" fields "${row}")
  list(LENGTH fields nf)
  if(NOT nf EQUAL 51)
    fail("log row has ${nf} fields: ${row}")
  endif()
  file(READ ${log} text)
  if(text MATCHES "nan|inf")
    fail("the log has a non-finite value")
  endif()
  # Fault bits (every 10th row): only the informational ones and those a virtual machine's
  # scheduling causes are allowed (target_singular 8, reference_stale 2048, torque_saturated
  # 8192); a target, encoder, torque-zero or configuration fault fails the run.
  math(EXPR forbidden "0xFFFFFFFF & ~(8 | 2048 | 8192)")
  foreach(i RANGE 1 ${rows} 10)
    list(GET lines ${i} row)
    string(REPLACE "," ";" fields "${row}")
    foreach(m RANGE 0 11)
      math(EXPR column "3 + 4 * ${m} + 3")
      list(GET fields ${column} bits)
      math(EXPR bad "${bits} & ${forbidden}")
      if(NOT bad EQUAL 0)
        fail("log row ${i}: motor ${m} has fault bits ${bits}")
      endif()
    endforeach()
  endforeach()
endfunction()

if(CASE STREQUAL "help")
  replay(ARGS --help)
  if(NOT rc STREQUAL "0" OR NOT out MATCHES "--duration SECONDS" OR NOT out MATCHES "--scenario FILE"
     OR NOT out MATCHES "--backend mock")
    fail("--help")
  endif()
elseif(CASE STREQUAL "run")
  # The contract's CI run: 2 s on the mock backend with the built-in scenario.
  replay(ARGS --duration 2 --backend mock --log ${WORK_DIR}/log.csv --watchdog-ms ${WATCHDOG_MS})
  expect_run(${WORK_DIR}/log.csv 1000)
elseif(CASE STREQUAL "run_scenario")
  replay(ARGS --duration 1 --scenario ${SCENARIO} --log ${WORK_DIR}/log.csv --log-every 8 --watchdog-ms ${WATCHDOG_MS})
  expect_run(${WORK_DIR}/log.csv 250)
elseif(CASE STREQUAL "estop")
  # SIGINT is the emergency stop: the run ends early, tripped, exit 1, statistics still printed.
  execute_process(COMMAND sh -c "\"${REPLAY}\" --duration 60 --watchdog-ms ${WATCHDOG_MS} --log \"${WORK_DIR}/log.csv\" & pid=$!; sleep 2; kill -INT $pid; wait $pid"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc STREQUAL "1" OR NOT out MATCHES "stopped: emergency stop" OR NOT out MATCHES "\nservo ")
    fail("SIGINT did not stop the run with the emergency stop")
  endif()
elseif(CASE STREQUAL "error_duration")
  replay(ARGS --duration -1)
  expect_error("--duration")
elseif(CASE STREQUAL "error_duration_text")
  replay(ARGS --duration two)
  expect_error("--duration: 'two'")
elseif(CASE STREQUAL "error_duration_syntax")
  # The tools' one number parser: no hexadecimal, no spaces, nothing out of range.
  foreach(bad "0x1p-2" " 0.5" "0.5 " "1e400" "nan")
    replay(ARGS --duration "${bad}")
    expect_error("--duration: '${bad}'")
  endforeach()
elseif(CASE STREQUAL "fault_summary")
  # A fault bit that is set shows in the summary with its name: a scenario whose target is
  # out of Arm 2's reach sets target_unreachable on theta21..theta23 from the first sample.
  write_input(far.csv "t,a1x,a1y,a1z,a1h,a2x,a2y,a2z,a3x,a3y,a3z,a4x,a4y,a4z,wheel_rate\n0,0.4,0,-0.19,0,0,-0.16,-2,0.05,0.2,-0.25,0.2,0,0.11,0\n0.5,0.4,0,-0.19,0,0,-0.16,-2,0.05,0.2,-0.25,0.2,0,0.11,0\n")
  replay(ARGS --duration 0.2 --scenario ${far.csv} --log ${WORK_DIR}/log.csv --watchdog-ms ${WATCHDOG_MS})
  if(NOT rc STREQUAL "0")
    fail("expected exit status 0")
  endif()
  # (from the first frames: sample 0 holds the frame built before the threads start)
  if(NOT out MATCHES "\n  theta21 +target_unreachable +[0-9]+ [(] *[0-9.]+ %[)], first at 0[.]0[0-9]+ s\n")
    fail("the summary does not show theta21's target_unreachable from the first frames")
  endif()
elseif(CASE STREQUAL "run_mujoco")
  # --backend mujoco (builds with MuJoCo): 2 s of the bundled stand scenario on the whole robot.
  # The contract of a run (the statistics, the log, no fault but the allowed ones), no trip, and
  # the robot did not fall: its summary line says "standing".
  replay(ARGS --backend mujoco --duration 2 --scenario ${SCENARIO} --log ${WORK_DIR}/log.csv --watchdog-ms ${WATCHDOG_MS})
  expect_run(${WORK_DIR}/log.csv 1000)
  if(out MATCHES "stopped: ")
    fail("the run tripped")
  endif()
  if(NOT out MATCHES "arms_rt_runner: backend mujoco, " OR NOT out MATCHES
     "[)]\nrobot: standing [(]largest tilt [0-9.]+ deg, torso height [0-9.]+ to [0-9.]+ m, [0-9.]+ m at the start, the torso never touched the ground; [0-9.]+ s simulated[)]\n")
    fail("the robot did not stand, or no robot line")
  endif()
elseif(CASE STREQUAL "error_backend_mujoco")
  # Builds without MuJoCo: --backend mujoco is a clear usage error.
  replay(ARGS --backend mujoco)
  expect_error("--backend: 'mujoco' is not available in this build: it was configured without MuJoCo")
elseif(CASE STREQUAL "error_watchdog")
  replay(ARGS --watchdog-ms 0)
  expect_error("--watchdog-ms: '0'")
elseif(CASE STREQUAL "error_backend")
  replay(ARGS --backend pci)
  expect_error("--backend: 'pci'")
elseif(CASE STREQUAL "error_unknown_option")
  replay(ARGS --fast)
  expect_error("unknown option '--fast'")
elseif(CASE STREQUAL "error_missing_value")
  replay(ARGS --scenario)
  expect_error("--scenario needs a value")
elseif(CASE STREQUAL "error_scenario_missing")
  replay(ARGS --scenario ${WORK_DIR}/absent.csv)
  expect_error("cannot open")
elseif(CASE STREQUAL "error_scenario_directory")
  replay(ARGS --scenario ${WORK_DIR})
  expect_error("--scenario: cannot read" "not a regular file")
elseif(CASE STREQUAL "error_scenario_malformed")
  write_input(bad.csv "t,a1x,a1y,a1z,a1h,a2x,a2y,a2z,a3x,a3y,a3z,a4x,a4y,a4z,wheel_rate\n0,0.2,0,-0.3,0,0,-0.2,-0.3,0,0.2,-0.3,0,0,0.3,0\n1,0.2,0,-0.3,0,0,-0.2,oops,0,0.2,-0.3,0,0,0.3,0\n")
  replay(ARGS --scenario ${bad.csv})
  expect_error("line 3" "a2z")
else()
  message(FATAL_ERROR "rt_runner_test.cmake: unknown CASE ${CASE}")
endif()
