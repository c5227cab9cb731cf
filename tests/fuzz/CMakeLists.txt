# Fuzz targets: tests/fuzz/fuzz_<name>.cpp, each defining LLVMFuzzerTestOneInput and trapping on
# a broken promise (fuzz_input.hpp).
#  * Always (with the tests): fuzz_<name>_replay, the target with a small main (replay_main.cpp)
#    instead of libFuzzer, built with the normal compiler; CTest runs it on the committed seed
#    corpus (corpus/<name>/, made by make_corpus.py) and on every input that ever failed
#    (regression/<name>/).
#    ARMS_FUZZ_REPLAYS=OFF leaves them out: the sanitizer build (scripts/test.sh --sanitize) does,
#    because scripts/fuzz.sh runs every one of those inputs under clang's ASan + UBSan before it
#    fuzzes (libFuzzer executes each file of the corpus directories it is given first).
#  * With ARMS_BUILD_FUZZERS (clang only): fuzz_<name>, the libFuzzer binary with ASan + UBSan.
#    scripts/fuzz.sh builds and runs them.
option(ARMS_FUZZ_REPLAYS "Build the fuzz targets' replays and run them on the corpus and regression inputs" ON)
file(GLOB ARMS_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
set(ARMS_FUZZ_TARGETS "")
foreach(source IN LISTS ARMS_FUZZ_SOURCES)
  get_filename_component(name ${source} NAME_WE)  # fuzz_trajectory
  string(REGEX REPLACE "^fuzz_" "" short ${name})  # trajectory
  list(APPEND ARMS_FUZZ_TARGETS ${name})
  if(ARMS_FUZZ_REPLAYS)
    add_executable(${name}_replay ${source} replay_main.cpp)
    target_include_directories(${name}_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples)
    target_link_libraries(${name}_replay PRIVATE arms::control arms_project_options)
    add_test(NAME fuzz.${short}.replay
             COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${short} ${CMAKE_CURRENT_SOURCE_DIR}/regression/${short})
  endif()
  if(ARMS_BUILD_FUZZERS)
    add_executable(${name} ${source})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples)
    target_link_libraries(${name} PRIVATE arms::control arms_project_options)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
                           -fno-omit-frame-pointer -g)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endif()
endforeach()
if(ARMS_BUILD_FUZZERS)
  add_custom_target(arms_fuzzers DEPENDS ${ARMS_FUZZ_TARGETS})
endif()
