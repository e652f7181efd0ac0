add_library(heed_eval
  devset.cc
  devset_parts.cc
  novel_devset.cc
  score.cc
  report.cc
  evaluator.cc
)
target_link_libraries(heed_eval PUBLIC heed_core heed_sim nlohmann_json::nlohmann_json Threads::Threads)
