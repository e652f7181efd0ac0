# heed_perception: AprilTag detection, table-frame registration (PnP), ray
# fusion, block estimation and tracking (paper, section II-B).
add_library(heed_perception
  desk_layout.cc
  tag_detector.cc
  ray_fusion.cc
  table_registration.cc
  block_estimator.cc
  block_tracker.cc
  perception.cc
  perceived_desk.cc
  perceived_desk_json.cc
  world_state_json.cc
  stale_gap_bridge.cc
)
heed_module_headers(heed_perception engine/perception)
target_link_libraries(heed_perception
  PUBLIC heed_core heed_io ${OpenCV_LIBS} nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE apriltag::apriltag)
