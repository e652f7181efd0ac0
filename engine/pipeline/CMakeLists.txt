add_library(heed_pipeline
  lagged_recognizer.cc
  live_reconciler.cc
  pipeline.cc
  recorded_replay.cc
  review_recognition.cc
  recognize_source.cc
  recognition_json.cc
  session_trace.cc
  sight_monitor.cc
  throughput_bench.cc
)
target_link_libraries(heed_pipeline PUBLIC heed_perception heed_saliency heed_relevance heed_hammer heed_io Threads::Threads)
target_link_libraries(heed_pipeline PUBLIC nlohmann_json::nlohmann_json)
