# Tests of engine/robot: Simon's desk model, and the robot link against
# Simon's stand-in over loopback (free ports, bounded timeouts).
find_package(Qt5 5.12 REQUIRED COMPONENTS Core Network WebSockets)
heed_add_test(heed_robot_test
  SOURCES simon_world_test.cc robot_link_test.cc bridge_faults_test.cc
  LIBS heed_robot Qt5::Core Qt5::Network Qt5::WebSockets)

# heed_interfaces/ (the ROS 2 package) read by a parser of the .action/.srv
# grammar and checked against what the client and simon-sim send.
heed_add_test(heed_robot_interface_test
  SOURCES interface_test.cc
  LIBS heed_robot Qt5::Core Qt5::Network Qt5::WebSockets)

# The one heavy robot test: the first shared example recognised from its
# pixels (1-2 minutes of CPU), then sent to Simon over loopback.
if(EXISTS "${HEED_SHARED_DIR}/scenarios/task1-example.json")
  set(HEED_ROBOT_EXAMPLES_DIR "${HEED_SHARED_DIR}/scenarios")
else()
  set(HEED_ROBOT_EXAMPLES_DIR "${CMAKE_SOURCE_DIR}/resources/scenarios")
endif()
heed_add_test(heed_robot_end_to_end_test
  SOURCES end_to_end_test.cc
  LIBS heed_robot heed_pipeline heed_scenario_bridge Qt5::Core)
target_compile_definitions(heed_robot_end_to_end_test PRIVATE HEED_EXAMPLES_DIR="${HEED_ROBOT_EXAMPLES_DIR}")
