# libFuzzer targets (HEED_FUZZ=ON, clang only; docs/fuzzing.md). Not part of
# the test suite: scripts/fuzz.sh builds them in build-fuzz and runs each for
# a bounded time over its corpus in tests/fuzz/corpus/<target>/.
include_directories(${CMAKE_SOURCE_DIR})

function(heed_add_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name}_fuzzer ${name}_fuzzer.cc)
  target_link_libraries(${name}_fuzzer PRIVATE ${F_LIBS})
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
endfunction()

heed_add_fuzzer(scenario_loader LIBS heed_sim)
heed_add_fuzzer(desk_layout LIBS heed_perception)
heed_add_fuzzer(calibration LIBS heed_io)
heed_add_fuzzer(task_script LIBS heed_task)
heed_add_fuzzer(session_meta LIBS heed_session)

add_custom_target(heed_fuzzers DEPENDS
  scenario_loader_fuzzer desk_layout_fuzzer calibration_fuzzer task_script_fuzzer session_meta_fuzzer)

# What comes over the network (issue 23): simon-sim's message handler and
# RobotLink's reply reader, one WebSocket text message per input.
# heed_robot links Qt and nlohmann_json privately; the targets use both
# themselves (simon_message runs Simon's Qt event loop, both write replies
# as JSON).
heed_add_fuzzer(simon_message LIBS heed_robot Qt5::Core nlohmann_json::nlohmann_json)
heed_add_fuzzer(robot_reply LIBS heed_robot nlohmann_json::nlohmann_json)
add_dependencies(heed_fuzzers simon_message_fuzzer robot_reply_fuzzer)

# The calibration reader on YAML/JSON with nesting (issue 23): built from
# calibration.cc and heed_core alone, so the fuzz build needs no renderer.
add_executable(calibration_yaml_fuzzer calibration_yaml_fuzzer.cc ${CMAKE_SOURCE_DIR}/engine/io/calibration.cc)
target_link_libraries(calibration_yaml_fuzzer PRIVATE heed_core opencv_core)
target_link_options(calibration_yaml_fuzzer PRIVATE -fsanitize=fuzzer)
add_dependencies(heed_fuzzers calibration_yaml_fuzzer)
