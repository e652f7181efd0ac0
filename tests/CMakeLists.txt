# Test binaries mirror the source tree: tests/engine/<module>/<file>_test.cc.
# Shared scenarios live in ../shared/scenarios (beside the checkout, as the
# project is laid out) with copies in resources/scenarios.
set(HEED_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder beside the checkout")

# The tests may look at anything (truth included, to check against): every
# target of the test tree has the whole repository as include root.
include_directories(${CMAKE_SOURCE_DIR})

function(heed_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    HEED_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    HEED_RESOURCE_DIR="${HEED_RESOURCE_DIR}"
    HEED_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

add_subdirectory(engine)
add_subdirectory(app)
add_subdirectory(ui)
add_subdirectory(bench)
add_subdirectory(robot)
add_subdirectory(cmake)
