# Packaging tests.

# 1. Every public header compiles on its own, also with -fno-exceptions -fno-rtti.
file(GLOB_RECURSE ARMS_PUBLIC_HEADERS CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/arms/*.hpp)
set(ARMS_SELF_CONTAINED_SOURCES "")
foreach(header IN LISTS ARMS_PUBLIC_HEADERS)
  string(MAKE_C_IDENTIFIER ${header} stem)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/self_contained/${stem}.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${header}\"\n#include \"${header}\"  // include guard / pragma once\n")
  list(APPEND ARMS_SELF_CONTAINED_SOURCES ${source})
endforeach()
add_library(arms_headers_self_contained OBJECT ${ARMS_SELF_CONTAINED_SOURCES})
target_link_libraries(arms_headers_self_contained PRIVATE arms::control arms_project_options)
target_compile_options(arms_headers_self_contained PRIVATE -fno-exceptions -fno-rtti -Wfloat-equal)
# The object library is part of `all`, so a header that does not compile alone fails the build;
# the test below makes that visible in the test report too.
add_test(NAME package.headers_self_contained
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target arms_headers_self_contained)

# 2. Install into a temporary prefix and build a consumer with find_package(arms_control)
#    (tests/package/consumer: the README's "cmake --install" way).
set(ARMS_INSTALL_PREFIX ${CMAKE_CURRENT_BINARY_DIR}/install-prefix)
set(ARMS_CONSUMER_BUILD ${CMAKE_CURRENT_BINARY_DIR}/consumer-build)
add_test(NAME package.install
         COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${ARMS_INSTALL_PREFIX})
add_test(NAME package.consumer_configure
         COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/consumer -B ${ARMS_CONSUMER_BUILD}
                 -DCMAKE_PREFIX_PATH=${ARMS_INSTALL_PREFIX} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
add_test(NAME package.consumer_build COMMAND ${CMAKE_COMMAND} --build ${ARMS_CONSUMER_BUILD})
add_test(NAME package.consumer_run COMMAND ${ARMS_CONSUMER_BUILD}/arms_consumer)
set_tests_properties(package.install PROPERTIES FIXTURES_SETUP arms_installed)
set_tests_properties(package.consumer_configure PROPERTIES FIXTURES_REQUIRED arms_installed
                     FIXTURES_SETUP arms_consumer_configured)
set_tests_properties(package.consumer_build PROPERTIES FIXTURES_REQUIRED arms_consumer_configured
                     FIXTURES_SETUP arms_consumer_built)
set_tests_properties(package.consumer_run PROPERTIES FIXTURES_REQUIRED arms_consumer_built
                     PASS_REGULAR_EXPRESSION "theta_ref ok")

# 3. The same consumer with arms_control from source: add_subdirectory() and FetchContent
#    (offline: SOURCE_DIR is this tree). Each configures, builds and runs the consumer, then
#    runs the consumer's own install: no arms_control file in it (ARMS_INSTALL defaults to
#    top level only), unless the consumer asks for them with -DARMS_INSTALL=ON.
foreach(kind subdirectory fetchcontent)
  add_test(NAME package.consumer_${kind}
           COMMAND ${CMAKE_COMMAND} -DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/${kind}
                   -DARMS_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${kind}
                   -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
endforeach()
add_test(NAME package.consumer_subdirectory_install_on
         COMMAND ${CMAKE_COMMAND} -DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/subdirectory
                 -DARMS_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/subdirectory_install_on
                 -DCXX=${CMAKE_CXX_COMPILER} -DARMS_INSTALL=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(package.consumer_subdirectory package.consumer_fetchcontent
                     package.consumer_subdirectory_install_on PROPERTIES TIMEOUT 300)
