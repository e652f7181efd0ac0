add_library(heed_eval
  devset.cc
  score.cc
)
target_link_libraries(heed_eval PUBLIC heed_core nlohmann_json::nlohmann_json)
