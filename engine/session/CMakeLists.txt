# heed_session: a session folder (lossless camera streams + SQLite of every
# stage's output, the task and the teacher's edits), its recording, crash
# recovery and replay (docs/session-format.md).
find_package(SQLite3 REQUIRED)
add_library(heed_session
  sqlite_db.cc
  frame_store.cc
  layout_json.cc
  session.cc
  session_recording.cc
  session_csv.cc
  session_source.cc
  session_review.cc
)
heed_module_headers(heed_session engine/session)
target_link_libraries(heed_session PUBLIC heed_core heed_io heed_perception heed_pipeline heed_task SQLite::SQLite3
  ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
