# heed_task: the task model (draft, review edits, registrations) and task
# script export/import.
add_library(heed_task
  task_action.cc
  review_folder.cc
  task_draft.cc
  task_script.cc
)
target_link_libraries(heed_task PUBLIC heed_hammer heed_core nlohmann_json::nlohmann_json)
