# Tests of engine/relevance.
heed_add_test(relevance_tracker_test SOURCES relevance_tracker_test.cc LIBS heed_relevance)
heed_add_test(shake_detector_test SOURCES shake_detector_test.cc LIBS heed_relevance)
heed_add_test(relevance_json_test SOURCES relevance_json_test.cc LIBS heed_relevance)
heed_add_test(relevance_scenario_test SOURCES relevance_scenario_test.cc
  LIBS heed_relevance heed_saliency heed_perception heed_io heed_render heed_sim)
heed_add_test(trv_integrator_test SOURCES trv_integrator_test.cc LIBS heed_relevance)
