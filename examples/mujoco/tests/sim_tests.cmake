# SPDX-License-Identifier: MIT
# The arms_sim runs CTest makes (included by examples/mujoco/CMakeLists.txt). Release: each experiment
# (shortened where needed, rendering off) asserts "passed"; about 1.2 min in all on a 2-core machine.
# Sanitizer builds (ARMS_SANITIZE): the model test, the option tests and a 2 s stand only (the
# instrumented loop is several times slower; the physics is the same).
set(_sim_script ${CMAKE_CURRENT_SOURCE_DIR}/tests/sim_test.cmake)
set(_sim_work ${CMAKE_CURRENT_BINARY_DIR}/sim_test_runs)
function(arms_sim_test name case)
  add_test(NAME mujoco.sim.${name}
           COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:arms_sim> -DCASE=${case} -DWORK_DIR=${_sim_work}/${name}
                   "-DARGS=${ARGN}" "-DMATCH=${ARMS_SIM_TEST_MATCH}" -P ${_sim_script})
  set_tests_properties(mujoco.sim.${name} PROPERTIES TIMEOUT 300)
endfunction()
arms_sim_test(bad_option bad --experiment stand --output-dir ${_sim_work}/bad --bogus)
arms_sim_test(bad_experiment bad --experiment fly --output-dir ${_sim_work}/bad)
arms_sim_test(bad_number bad --experiment stand --output-dir ${_sim_work}/bad --friction 0.8x)
arms_sim_test(bad_range bad --experiment stand --output-dir ${_sim_work}/bad --mass-scale -1)
arms_sim_test(bad_mode bad --experiment stand --output-dir ${_sim_work}/bad --trajectory-mode fast)
arms_sim_test(missing_dir bad --experiment stand)
arms_sim_test(bad_slope bad --experiment exp4 --output-dir ${_sim_work}/bad --slope-deg 16)
arms_sim_test(slope_elsewhere bad --experiment exp2 --output-dir ${_sim_work}/bad --slope-deg 5)
arms_sim_test(bad_step bad --experiment exp7 --output-dir ${_sim_work}/bad --step-mm 90)
arms_sim_test(bad_lawn bad --experiment exp7 --output-dir ${_sim_work}/bad --slope-deg 12)
arms_sim_test(step_elsewhere bad --experiment exp4 --output-dir ${_sim_work}/bad --step-mm 60)
arms_sim_test(bad_block_height bad --experiment exp5 --output-dir ${_sim_work}/bad --block-height-mm 65)
arms_sim_test(bad_block_seed bad --experiment exp5 --output-dir ${_sim_work}/bad --block-seed -1)
arms_sim_test(bad_block_seed_number bad --experiment exp5 --output-dir ${_sim_work}/bad --block-seed 3x)
arms_sim_test(block_seed_elsewhere bad --experiment exp7 --output-dir ${_sim_work}/bad --block-seed 3)
arms_sim_test(block_height_elsewhere bad --experiment exp4 --output-dir ${_sim_work}/bad --block-height-mm 40)
if(ARMS_SANITIZE)
  arms_sim_test(stand_short keys --experiment stand --duration 2)
else()
  arms_sim_test(stand run --experiment stand)
  arms_sim_test(stand_paper_mode run --experiment stand --trajectory-mode paper --mass-scale 1.2 --friction 0.5)
  arms_sim_test(exp2 run --experiment exp2)
  arms_sim_test(exp3 run --experiment exp3)
  # The heaviest payload at the lowest friction with the lightest robot: open loop the wheel slipped while the
  # box was dragged off its block and the robot drove 0.429 m of 0.675 m (15 % allowed); closed on the pose
  # estimate, 0.668 m. About 4 s.
  arms_sim_test(exp3_low_friction run --experiment exp3 --friction 0.5 --payload-kg 1 --mass-scale 0.8)
  arms_sim_test(exp6 run --experiment exp6)
  arms_sim_test(exp4 run --experiment exp4)
  # The ground's friction at the range's low end with the lightest robot: open loop, the wheel and the feet
  # slipped 3.7 cm on the 10 deg incline (2 cm allowed); closed on the pose estimate, 2 mm. About 4 s.
  arms_sim_test(exp4_low_friction run --experiment exp4 --friction 0.5 --mass-scale 0.8)
  # The steepest incline at the lowest friction: the drive down with the feet lifted would need 0.68 (the wheel
  # alone holds); the legs carry the torso instead (a narrow stance pressed into the ground, the feet braking on
  # the way down). With the feet lifted the robot slid 7 m down and fell. About 6 s.
  arms_sim_test(exp4_steep_slippery run --experiment exp4 --slope-deg 15 --friction 0.5)
  arms_sim_test(exp7 run --experiment exp7)  # the whole 98 s course: 10-13 s on an idle 2-core machine
  # The corner of its ranges at the low friction (the step-up, the lawn and the way back slipped there).
  arms_sim_test(exp7_friction_low run --experiment exp7 --friction 0.5 --slope-deg 10 --mass-scale 1.2)
  # The crawl until the torso is past the field's far edge and the 2 cm beyond (at 104.8 s of the 125.4 s
  # plan), at mass x1.1: open loop the torso lagged its plan by up to 3.5 cm and stopped short at 0.93 m
  # (tilt 18 deg); closed on the pose estimate (crawl_feedback.hpp) it crosses.
  arms_sim_test(exp5 run --experiment exp5 --duration 106 --mass-scale 1.1)
  # The corner of both ranges, mass x1.2 with friction 1.2, through the wheel's first swing (about 3 s):
  # with the hips at F the torso pitched nose-down 0.026 rad and the wheel, planned 8 mm over the first
  # block, clipped its front edge and pushed the torso back 10 cm on its passive wheels (0.05 m for 0.10 m
  # at 8 s); the swing's clearance for that yield (BlockCrawl::sag()) keeps it off.
  arms_sim_test(exp5_heavy_grippy run --experiment exp5 --duration 8 --mass-scale 1.2 --friction 1.2)
  # The paper's trajectory mode through the first 30 s and their touch-downs (about 6 s): with the
  # feet's swings planned faster than the joints' acceleration limit the reference overshot each and rang,
  # and by 30 s the run was off its plan (3.2 m for 0.39 m: the torso rolled back at 21 s).
  arms_sim_test(exp5_paper run --experiment exp5 --trajectory-mode paper --duration 30)
endif()
