# Sessions (issue 13): the folder format and bad input from hand-made frames
# (fast), and recording, replay and SIGKILL recovery of a short rendered clip.
heed_add_test(session_test SOURCES session_test.cc LIBS heed_session heed_sim)
# The review's edit log as a sink, and read back for reopening (fast).
heed_add_test(session_review_test SOURCES session_review_test.cc LIBS heed_session)
heed_add_test(session_replay_test SOURCES session_replay_test.cc LIBS heed_session heed_scenario_bridge heed_sim)
# The session's stored desk layout, read back (no frames, fast).
heed_add_test(layout_json_test SOURCES layout_json_test.cc LIBS heed_session)
