# Session traces and the replay of a recorded session (no rendering).
heed_add_test(session_trace_test SOURCES session_trace_test.cc LIBS heed_pipeline)
# A whole run over a frame source, and a source that fails (hand-made frames).
heed_add_test(recognize_source_test SOURCES recognize_source_test.cc LIBS heed_pipeline)
# What recognition says when it cannot see (issue 23; hand-made frames).
heed_add_test(sight_monitor_test SOURCES sight_monitor_test.cc LIBS heed_pipeline)
# Live recognition (zero-lag HAMMER reconciled with the lagged one) and
# re-deciding a recorded demonstration (issue 10).
heed_add_test(live_recognition_test SOURCES live_reconciler_test.cc review_recognition_test.cc LIBS heed_pipeline)
# End to end: `heed eval` on the two shared example demonstrations, from
# pixels, must recognise both exactly (issue 5).
if(EXISTS "${HEED_SHARED_DIR}/scenarios/task1-example.json")
  set(HEED_EXAMPLES_DIR "${HEED_SHARED_DIR}/scenarios")
else()
  set(HEED_EXAMPLES_DIR "${CMAKE_SOURCE_DIR}/resources/scenarios")
endif()
add_test(NAME eval_shared_examples
  COMMAND heed eval --require-correct --jobs 2 --json ${CMAKE_CURRENT_BINARY_DIR}/eval_shared_examples.json
          ${HEED_EXAMPLES_DIR}/task1-example.json ${HEED_EXAMPLES_DIR}/task2-example.json)
set_tests_properties(eval_shared_examples PROPERTIES TIMEOUT 1800 PROCESSORS 2)
# The same run's perception against truth: untouched blocks within 2 mm at
# the median (they measure about 0.5-1 mm), a current estimate in 90 % of
# the block-frames.
set_tests_properties(eval_shared_examples PROPERTIES FIXTURES_SETUP eval_shared_report)
add_test(NAME eval_shared_examples_perception
  COMMAND ${CMAKE_COMMAND} -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/eval_shared_examples.json
          -DMAX_UNTOUCHED_MEDIAN_MM=2 -DMIN_CURRENT=0.9 -P ${CMAKE_CURRENT_SOURCE_DIR}/eval_perception_check.cmake)
set_tests_properties(eval_shared_examples_perception PROPERTIES FIXTURES_REQUIRED eval_shared_report)
# Tracking a recording's measurements again (heed eval --retrack): the
# first 240 frames of the shared task-1 example, rendered.
heed_add_test(recorded_retrack_test SOURCES recorded_retrack_test.cc
  LIBS heed_pipeline heed_scenario_bridge heed_sim)
