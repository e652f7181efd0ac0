# heed_relevance: Task Relevance Values (paper, eq. (1)) and registration by
# shaking (section III-C).
add_library(heed_relevance
  relevance_json.cc
  relevance_tracker.cc
  shake_detector.cc
  trv_integrator.cc
)
heed_module_headers(heed_relevance engine/relevance)
target_link_libraries(heed_relevance PUBLIC heed_core heed_perception Eigen3::Eigen ${OpenCV_LIBS}
  nlohmann_json::nlohmann_json)
