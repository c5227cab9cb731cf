# The property run at scale (arms_property_run.cpp): N random streams per scalar type and mode.
# CTest runs 10^5 per type and mode in an optimised build without sanitizers, 10^4 otherwise
# (ASan/UBSan make it about 10x slower). A long run: build/tests/property/arms_property_run --streams 10000000
add_executable(arms_property_run arms_property_run.cpp)
target_include_directories(arms_property_run PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(arms_property_run PRIVATE arms::control arms_project_options)
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT ARMS_SANITIZE)
  set(ARMS_PROPERTY_STREAMS 100000)
else()
  set(ARMS_PROPERTY_STREAMS 10000)
endif()
add_test(NAME property.trajectory_at_scale COMMAND arms_property_run --streams ${ARMS_PROPERTY_STREAMS} --length 300)
set_tests_properties(property.trajectory_at_scale PROPERTIES TIMEOUT 600)
