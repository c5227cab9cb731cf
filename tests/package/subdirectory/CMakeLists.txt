# A downstream project that builds arms_control from its source tree with add_subdirectory(),
# as the README shows. -DARMS_SOURCE_DIR=<the arms_control tree> (in a real project: a
# submodule or a copy, e.g. third_party/arms_control).
cmake_minimum_required(VERSION 3.21)
project(arms_consumer_subdirectory LANGUAGES CXX)
add_subdirectory(${ARMS_SOURCE_DIR} ${CMAKE_BINARY_DIR}/arms_control)
add_executable(arms_consumer ${CMAKE_CURRENT_SOURCE_DIR}/../consumer/main.cpp)
target_link_libraries(arms_consumer PRIVATE arms::control)
install(TARGETS arms_consumer)  # the consumer's own install: without arms_control's headers (ARMS_INSTALL)
