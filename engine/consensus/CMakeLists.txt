# heed_consensus: several recognised demonstrations of one task aligned
# (a multiple alignment over their actions) and voted into one script, with
# each step's agreement and questions where the vote is split or close
# (docs/consensus.md).
add_library(heed_consensus
  action_alignment.cc
  consensus.cc
  consensus_export.cc
  consensus_json.cc
  demonstration.cc
  demonstration_reader.cc
)
heed_module_headers(heed_consensus engine/consensus)
target_link_libraries(heed_consensus PUBLIC heed_task heed_session heed_pipeline heed_hammer heed_core
  nlohmann_json::nlohmann_json)
