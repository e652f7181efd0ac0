# Tests of engine/robot: Simon's desk model, and the robot link against
# Simon's stand-in over loopback (free ports, bounded timeouts).
heed_add_test(heed_robot_test
  SOURCES simon_world_test.cc robot_link_test.cc
  LIBS heed_robot)
