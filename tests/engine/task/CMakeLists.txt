# Tests of engine/task.
heed_add_test(heed_task_test
  SOURCES review_folder_test.cc review_session_test.cc task_draft_test.cc task_script_test.cc task_export_test.cc
  LIBS heed_task heed_pipeline)
