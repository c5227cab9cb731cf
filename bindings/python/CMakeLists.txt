# The Python module arms_control (pybind11 + numpy), built into <build>/python/ so that
# PYTHONPATH=<build>/python imports it; the C++ library stays header-only and Python-free.
# ARMS_BUILD_PYTHON: AUTO (built when the interpreter's headers and pybind11 are found),
# ON (required), OFF. Never built with ARMS_SANITIZE: a Python interpreter that was not built
# with the sanitizers loads an instrumented module only with the runtime preloaded
# (LD_PRELOAD=libasan.so), which the sanitizer CI build does not do; the module is plain glue
# over the headers the sanitizer build already tests from C++.
if(ARMS_SANITIZE)
  if(ARMS_BUILD_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "ARMS_BUILD_PYTHON=ON with ARMS_SANITIZE: the module would need the sanitizer runtime "
                        "preloaded into python; configure with ARMS_BUILD_PYTHON=AUTO or OFF")
  endif()
  message(STATUS "arms_control Python module: skipped (ARMS_SANITIZE is set: python would need the sanitizer runtime preloaded)")
  return()
endif()

# Debian's interpreter is the one with python3-numpy, python3-pytest and python3-pybind11; another
# python3 earlier on PATH (pyenv, a venv) would lack them. Override with -DPython3_EXECUTABLE=...
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
if(ARMS_BUILD_PYTHON STREQUAL "ON")
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 REQUIRED CONFIG)
else()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.10 CONFIG QUIET)
  endif()
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(STATUS "arms_control Python module: skipped (needs python3-dev and pybind11-dev; scripts/install-deps.sh)")
    return()
  endif()
endif()
message(STATUS "arms_control Python module: built for ${Python3_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

set(ARMS_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
# NO_EXTRAS: no link-time optimisation (it doubled the link time for nothing measurable here).
pybind11_add_module(arms_control_python MODULE NO_EXTRAS
  src/module.cpp src/enums.cpp src/joints.cpp src/trajectory.cpp src/control.cpp src/kinematics.cpp src/robot.cpp)
target_link_libraries(arms_control_python PRIVATE arms::control arms_project_options)
# The units whose code runs once per Python call (registration, enums, records, the robot's
# per-sample calls, whose cost is the call itself) compile at -O1 (measured: 79 instead of 87
# CPU seconds for the whole module). The array loops (trajectory.cpp, control.cpp, kinematics.cpp) keep the
# build type's optimisation, so run() stays as fast as the C++ loop.
if(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
  set_source_files_properties(src/module.cpp src/enums.cpp src/joints.cpp src/robot.cpp PROPERTIES COMPILE_OPTIONS -O1)
endif()
set_target_properties(arms_control_python PROPERTIES
  OUTPUT_NAME arms_control
  LIBRARY_OUTPUT_DIRECTORY ${ARMS_PYTHON_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# The stubs next to the module, where editors and type checkers look for them.
add_custom_command(TARGET arms_control_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/arms_control.pyi ${ARMS_PYTHON_DIR}/arms_control.pyi)

if(ARMS_BUILD_TESTS)
  # The C++ tools the tests compare with (skipped where they are not built).
  set(arms_tools_env "")
  if(TARGET arms_replay)
    list(APPEND arms_tools_env "ARMS_REPLAY=$<TARGET_FILE:arms_replay>")
  endif()
  if(TARGET exp1_joint_control)
    list(APPEND arms_tools_env "ARMS_EXP1=$<TARGET_FILE:exp1_joint_control>")
  endif()
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${ARMS_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;${arms_tools_env}"
    TIMEOUT 300)
endif()

# The C++ side of the speed comparison (benchmarks/bench_run.py); built only on request:
# cmake --build build --target arms_python_replay_loop
add_executable(arms_python_replay_loop EXCLUDE_FROM_ALL benchmarks/replay_loop.cpp)
target_link_libraries(arms_python_replay_loop PRIVATE arms::control arms_project_options)
