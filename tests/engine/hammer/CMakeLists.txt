# Tests of engine/hammer. synthetic_demo.h writes hand-made demonstration
# trajectories (not simulator truth) for the recogniser tests;
# hand_made_frames.h the exact positions the unit tests of its parts use.
heed_add_test(heed_hammer_test
  SOURCES confidence_test.cc forward_models_test.cc hammer_test.cc runner_up_test.cc questions_test.cc
          action_script_test.cc block_episodes_test.cc model_bank_test.cc lead_candidates_test.cc
          action_filter_test.cc place_resolver_test.cc pending_resolver_test.cc
  LIBS heed_hammer)
