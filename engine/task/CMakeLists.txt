# heed_task: the task model (draft, review edits, registrations) and task
# script export/import (heed-task/1, docs/task-script.md).
add_library(heed_task
  task_action.cc
  review_folder.cc
  review_session.cc
  task_draft.cc
  task_script.cc
  task_export.cc
)
heed_module_headers(heed_task engine/task)
target_link_libraries(heed_task PUBLIC heed_core heed_hammer heed_perception heed_relevance
  nlohmann_json::nlohmann_json)
