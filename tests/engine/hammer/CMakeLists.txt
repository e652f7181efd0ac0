# Tests of engine/hammer. synthetic_demo.h writes hand-made demonstration
# trajectories (not simulator truth) for the recogniser tests.
heed_add_test(heed_hammer_test
  SOURCES confidence_test.cc forward_models_test.cc hammer_test.cc runner_up_test.cc questions_test.cc
  LIBS heed_hammer)
