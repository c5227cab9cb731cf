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
                   "-DARGS=${ARGN}" -P ${_sim_script})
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
  arms_sim_test(exp6 run --experiment exp6)
  arms_sim_test(exp4 run --experiment exp4)
  arms_sim_test(exp7 run --experiment exp7)  # the whole 88 s course: about 11 s on an idle 2-core machine
  # The crawl until the torso is past the field's far edge (at 81 s of the 94 s plan).
  arms_sim_test(exp5 run --experiment exp5 --duration 86)
endif()
