# heed_eval: scenario sets (the development sets), scoring against their
# expected actions (Table I of the paper), the report, and `heed bench`'s
# throughput of the pipeline on rendered scenarios.
add_library(heed_eval
  devset.cc
  devset_parts.cc
  novel_devset.cc
  score.cc
  report.cc
  evaluator.cc
  perception_error.cc
  throughput_bench.cc
)
heed_module_headers(heed_eval engine/eval)
target_link_libraries(heed_eval PUBLIC heed_core heed_sim nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE heed_perception heed_pipeline heed_scenario_bridge ${OpenCV_LIBS})
