# The executable's own contract: `heed --help` lists every subcommand and
# needs no display; a bad scenario is refused with file, path and reason.
add_test(NAME heed_help COMMAND heed --help)
set_tests_properties(heed_help PROPERTIES
  PASS_REGULAR_EXPRESSION "simulate.*track.*recognize.*run.*eval.*devset"
  ENVIRONMENT "DISPLAY=;WAYLAND_DISPLAY=;QT_QPA_PLATFORM=")
add_test(NAME heed_simulate_refuses_bad_scenario
  COMMAND heed simulate ${CMAKE_SOURCE_DIR}/tests/data/sim/bad-unknown-step.json --out ${CMAKE_CURRENT_BINARY_DIR}/never)
set_tests_properties(heed_simulate_refuses_bad_scenario PROPERTIES
  PASS_REGULAR_EXPRESSION "bad-unknown-step.json: script\\[2\\].fly: unknown step")
# `heed export` -> `heed send`, and send's exit status per failure class.
add_test(NAME heed_export_send_cli
  COMMAND ${CMAKE_COMMAND} -DHEED=$<TARGET_FILE:heed> -DDATA=${CMAKE_SOURCE_DIR}/tests/data/robot
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/export_send -P ${CMAKE_CURRENT_SOURCE_DIR}/export_send_cli.cmake)
# A numeric option that is not a number says which option and what it got
# (issue 13: `--jobs x` said only "stoi").
add_test(NAME heed_numeric_option_named COMMAND heed eval --jobs x ${CMAKE_SOURCE_DIR}/resources/scenarios/task1-example.json)
set_tests_properties(heed_numeric_option_named PROPERTIES
  PASS_REGULAR_EXPRESSION "--jobs: expected a whole number from 1 to 256, got 'x'")
# A report with a number beyond a double (nlohmann's out_of_range.406, not a
# parse_error) is refused naming the file; before `heed eval --merge` caught
# every json::exception it ended the program (issue 13).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/huge_number_report.json "{\"scenarios\": [], \"wall_s\": 1e400}\n")
add_test(NAME heed_eval_merge_refuses_number_beyond_double
  COMMAND heed eval --merge ${CMAKE_CURRENT_BINARY_DIR}/huge_number_report.json)
set_tests_properties(heed_eval_merge_refuses_number_beyond_double PROPERTIES
  PASS_REGULAR_EXPRESSION "heed eval --merge: [^\n]*huge_number_report.json: not JSON \\([^\n]*number overflow")
# `heed consensus` on hand-made recognitions, its refusals, and `heed export`
# of a consensus (issue 27).
add_test(NAME heed_consensus_cli
  COMMAND ${CMAKE_COMMAND} -DHEED=$<TARGET_FILE:heed> -DDATA=${CMAKE_SOURCE_DIR}/tests/data/robot
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/consensus_cli -P ${CMAKE_CURRENT_SOURCE_DIR}/consensus_cli.cmake)
# `heed simulate --video` and `heed recognize video:L,R`, with one file cut
# short (issue 25: a video that ends early is named, what was recognised
# up to there is kept).
add_test(NAME heed_video_source_cli
  COMMAND ${CMAKE_COMMAND} -DHEED=$<TARGET_FILE:heed> -DSCENARIO=${CMAKE_SOURCE_DIR}/resources/scenarios/task1-example.json
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/video_source_cli -P ${CMAKE_CURRENT_SOURCE_DIR}/video_source_cli.cmake)
set_tests_properties(heed_video_source_cli PROPERTIES TIMEOUT 900)
