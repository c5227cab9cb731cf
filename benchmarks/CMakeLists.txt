# Google Benchmark executables, one per area (benchmarks/bench_<area>.cpp).
# Run with e.g. --benchmark_repetitions=5 --benchmark_report_aggregates_only=true.
find_package(benchmark REQUIRED)

foreach(name IN ITEMS bench_qp bench_trajectory bench_control bench_robot)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE arms::control arms_project_options benchmark::benchmark_main)
endforeach()

# The two trajectory modes side by side (issue 6: paper vs no-overshoot).
add_executable(bench_trajectory_modes bench_trajectory_modes.cpp)
target_link_libraries(bench_trajectory_modes PRIVATE arms::control arms_project_options benchmark::benchmark_main)

# The kinematics area; with orocos-kdl (test-only dependency) also KDL's numerical IK for comparison.
add_executable(bench_kinematics bench_kinematics.cpp)
target_link_libraries(bench_kinematics PRIVATE arms::control arms_project_options benchmark::benchmark_main)
find_package(orocos_kdl CONFIG QUIET)
if(orocos_kdl_FOUND)
  target_compile_definitions(bench_kinematics PRIVATE ARMS_BENCH_WITH_KDL)
  target_include_directories(bench_kinematics PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_include_directories(bench_kinematics SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(bench_kinematics PRIVATE ${orocos_kdl_LIBRARIES})
endif()

# Instructions per call under valgrind's callgrind (scripts/count_instructions.sh), when valgrind's headers are
# installed (Debian: valgrind).
include(CheckIncludeFileCXX)
check_include_file_cxx(valgrind/callgrind.h ARMS_HAVE_CALLGRIND_H)
if(ARMS_HAVE_CALLGRIND_H)
  add_executable(bench_instructions bench_instructions.cpp)
  target_link_libraries(bench_instructions PRIVATE arms::control arms_project_options benchmark::benchmark)
  # Bind every symbol at load: a lazily bound libm call would count the dynamic linker's lookup (about 1000
  # instructions) into the first call that reaches it.
  target_link_options(bench_instructions PRIVATE -Wl,-z,now)
endif()
if(ARMS_HAVE_CALLGRIND_H AND ARMS_BUILD_TESTS)
  # Without valgrind the client requests are no-ops: the driver prepares its inputs and exits 0 (about 0.1 s);
  # a bad argument exits 2. The counts themselves: scripts/count_instructions.sh (minutes, not in CTest).
  add_test(NAME bench.instructions.runs COMMAND bench_instructions step worst double)
  add_test(NAME bench.instructions.usage
           COMMAND sh -c "\"$1\" step sideways double 2>/dev/null; test $? -eq 2" sh $<TARGET_FILE:bench_instructions>)
endif()
