# heed_hammer: HAMMER inverse/forward models, confidences (eq. 2) and task
# generation (eq. 3) over the relevant blocks (paper, section III-B).
add_library(heed_hammer
  primitive.cc
  confidence.cc
  block_motion.cc
  forward_models.cc
  hammer_options.cc
  place_rule.cc
  recognized_action.cc
  reference_preference.cc
  block_episodes.cc
  model_bank.cc
  lead_candidates.cc
  action_script.cc
  action_filter.cc
  place_resolver.cc
  pending_resolver.cc
  hammer.cc
  recognized_action_json.cc
  questions.cc
)
heed_module_headers(heed_hammer engine/hammer)
target_link_libraries(heed_hammer PUBLIC heed_perception heed_relevance Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE heed_core)
