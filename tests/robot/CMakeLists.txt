# The roslibjs conformance test (issue 12): roslib, a rosbridge client this
# project did not write, drives `heed simon-sim` (tests/robot/js). node and
# npm come from Debian (scripts/setup.sh); roslib from npm, installed by
# scripts/setup.sh and, when missing, by the roslib_npm fixture below.
#
# HEED_TEST_NODE is the node every roslib test runs under: add_test(... COMMAND
# ${HEED_TEST_NODE} SCRIPT.mjs ...) with FIXTURES_REQUIRED roslib. By default
# the node on PATH: Debian 12's nodejs is 18.20.4, and roslib 2.1 with the
# dependencies locked in tests/robot/js works on it although their packages
# ask for node >= 20 (npm ci warns EBADENGINE); the scripts fail, saying so,
# under a node older than 18. Configure with -DHEED_TEST_NODE=/path/to/node to
# run them under another one. The tests fail, never skip, when node or npm is
# missing.
set(HEED_ROSLIB_DIR "${CMAKE_CURRENT_SOURCE_DIR}/js")
find_program(HEED_TEST_NODE node DOC "node the roslib tests (tests/robot/js) run under")
find_program(HEED_NPM npm)
if(HEED_TEST_NODE AND HEED_NPM)
  add_test(NAME roslib_npm
    COMMAND ${CMAKE_COMMAND} -DNPM=${HEED_NPM} -DJS_DIR=${HEED_ROSLIB_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/npm_install.cmake)
  set_tests_properties(roslib_npm PROPERTIES FIXTURES_SETUP roslib TIMEOUT 300)
  add_test(NAME roslib_conformance COMMAND ${HEED_TEST_NODE} conformance.mjs $<TARGET_FILE:heed>
           WORKING_DIRECTORY ${HEED_ROSLIB_DIR})
  set_tests_properties(roslib_conformance PROPERTIES FIXTURES_REQUIRED roslib TIMEOUT 120)
  # roslib against simon-sim answering as rosbridge 2.x does (issue 24): a
  # refused step, a busy Simon and an unknown action reach roslib's failed
  # callback as text; a cancel in the default threading comes too late.
  add_test(NAME roslib_bridge_faults COMMAND ${HEED_TEST_NODE} bridge_faults.mjs $<TARGET_FILE:heed>
           WORKING_DIRECTORY ${HEED_ROSLIB_DIR})
  set_tests_properties(roslib_bridge_faults PROPERTIES FIXTURES_REQUIRED roslib TIMEOUT 120)
else()
  add_test(NAME roslib_conformance COMMAND ${CMAKE_COMMAND} -P ${CMAKE_CURRENT_SOURCE_DIR}/missing_node.cmake)
  add_test(NAME roslib_bridge_faults COMMAND ${CMAKE_COMMAND} -P ${CMAKE_CURRENT_SOURCE_DIR}/missing_node.cmake)
endif()
