# Test helper: one gtest executable per call, discovered into CTest.
# Tests that read ../shared/data get its path as PGDVIO_SHARED_DATA and skip when it is absent.
set(PGDVIO_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "real-data fixtures")
# Sanitized code runs 5-20x slower, and the fault tests run whole simulated sequences: give them
# room so that a slow, shared machine does not turn into a timeout what is no finding.
if(PGDVIO_SANITIZE OR PGDVIO_FUZZ)
  set(PGDVIO_TEST_TIMEOUT 5400)
else()
  set(PGDVIO_TEST_TIMEOUT 600)
endif()
function(pgdvio_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main pgdvio::warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})  # shared test headers
  target_compile_definitions(${name} PRIVATE
    PGDVIO_SHARED_DATA="${PGDVIO_SHARED_DATA}"
    PGDVIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PGDVIO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${PGDVIO_TEST_TIMEOUT})
endfunction()

foreach(dir core imu state points planes drift estimator io sim eval report suite app api python robust robust_faults)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
