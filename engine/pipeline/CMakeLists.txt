# heed_pipeline: every stage of the recogniser wired for one frame pair, and
# the drivers over a frame source or a recorded session. It knows frame
# sources, never the simulator (engine/scenario_bridge renders scenarios).
add_library(heed_pipeline
  lagged_recognizer.cc
  live_reconciler.cc
  pipeline.cc
  recorded_replay.cc
  recorded_retrack.cc
  review_recognition.cc
  recognize_source.cc
  recognition_json.cc
  session_trace.cc
  sight_monitor.cc
)
heed_module_headers(heed_pipeline engine/pipeline)
target_link_libraries(heed_pipeline
  PUBLIC heed_core heed_io heed_perception heed_saliency heed_relevance heed_hammer ${OpenCV_LIBS}
         nlohmann_json::nlohmann_json Threads::Threads)
