# Tests of engine/perception.
heed_add_test(ray_fusion_test SOURCES ray_fusion_test.cc LIBS heed_perception)
heed_add_test(desk_layout_test SOURCES desk_layout_test.cc LIBS heed_perception heed_scenario_bridge)
heed_add_test(tag_detector_test SOURCES tag_detector_test.cc LIBS heed_perception apriltag::apriltag apriltag::apriltag-utils)
heed_add_test(table_registration_test SOURCES table_registration_test.cc
  LIBS heed_perception heed_scenario_bridge heed_sim)
heed_add_test(block_tracker_test SOURCES block_tracker_test.cc LIBS heed_perception)
# The whole example demonstrations against truth: a few minutes each, mostly
# rendering (one test per scenario so each renders once).
heed_add_test(perception_scenario_test SOURCES perception_scenario_test.cc
  LIBS heed_perception heed_scenario_bridge heed_sim)
heed_add_test(stale_gap_bridge_test SOURCES stale_gap_bridge_test.cc LIBS heed_perception)
# The desks a demonstration started from and ended on, as perceived.
heed_add_test(perceived_desk_test SOURCES perceived_desk_test.cc LIBS heed_perception)
# Windowed tag detection against the whole-frame search on one fast lowering
# (262 frames rendered once, both searches on each frame).
heed_add_test(perception_windowed_test SOURCES perception_windowed_test.cc
  LIBS heed_perception heed_scenario_bridge heed_sim)
heed_add_test(block_estimator_test SOURCES block_estimator_test.cc LIBS heed_perception)
