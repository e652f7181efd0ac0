# Widget tests (issue 10): tests/ui/<file>_test.cc mirror ui/<file>.cc.

# The task review panel (REVIEW): QTest under the offscreen platform.
add_executable(heed_review_panel_test review_panel_test.cc)
target_link_libraries(heed_review_panel_test PRIVATE heed_ui Qt5::Test GTest::gtest)
gtest_discover_tests(heed_review_panel_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 300)

# The views (VIEWS): camera view painter, TRV bars, confidence plot, Qt
# conversions; pixel checks on QImages painted offscreen. One binary, one
# test file per source file.
add_executable(heed_views_test views_test_main.cc
  qt_convert_test.cc
  view_painter_test.cc
  label_layout_test.cc
  camera_view_test.cc
  trv_bars_test.cc
  confidence_plot_test.cc
)
target_link_libraries(heed_views_test PRIVATE heed_ui Qt5::Test GTest::gtest)
# The label layout is tested on the shared examples' final desks.
target_compile_definitions(heed_views_test PRIVATE HEED_RESOURCE_DIR="${HEED_RESOURCE_DIR}")
gtest_discover_tests(heed_views_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 300)

# The window (WINDOW): the pipeline runner and the transport, the golden
# screenshots of the whole window (tests/data/ui/README.md), the real
# window under Xvfb, and a review process killed mid-review.
add_executable(heed_window_test window_test_main.cc
  pipeline_runner_test.cc
  transport_test.cc
  main_window_test.cc
)
target_link_libraries(heed_window_test PRIVATE heed_ui Qt5::Test GTest::gtest)
add_dependencies(heed_window_test heed)
target_compile_definitions(heed_window_test PRIVATE
  HEED_RESOURCE_DIR="${HEED_RESOURCE_DIR}"
  HEED_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data"
  HEED_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/window-test-output"
  HEED_BINARY="$<TARGET_FILE:heed>")
gtest_discover_tests(heed_window_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 600)

# Sessions in the teaching station (issue 13): recorded, reopened with
# their edits, a camera gap reported; cameras faster than processing
# (issue 26); a teacher's day of live demonstrations, each reviewed,
# exported and dry-run. Short clips, no golden images. The tests wait on
# what the window does, never on the time; the timeout is for a machine
# that runs the pipeline at a frame or two a second (the day test processes
# about 800 frames).
add_executable(heed_session_window_test window_test_main.cc session_window_test.cc)
target_link_libraries(heed_session_window_test PRIVATE heed_ui heed_session heed_scenario_bridge heed_sim Qt5::Test GTest::gtest)
target_compile_definitions(heed_session_window_test PRIVATE HEED_RESOURCE_DIR="${HEED_RESOURCE_DIR}")
gtest_discover_tests(heed_session_window_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 1500)

# Several demonstrations of one task in the window (issue 27): demonstrate
# again, combine, the agreement column, a source's frames, the export.
add_executable(heed_combine_window_test window_test_main.cc combine_window_test.cc)
target_link_libraries(heed_combine_window_test PRIVATE heed_ui heed_consensus Qt5::Test GTest::gtest)
target_compile_definitions(heed_combine_window_test PRIVATE HEED_RESOURCE_DIR="${HEED_RESOURCE_DIR}")
gtest_discover_tests(heed_combine_window_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 1500)

# The robot panel (issue 12): driven through its buttons against an
# in-process Simon on a free loopback port.
find_package(Qt5 5.12 REQUIRED COMPONENTS Network)
add_executable(heed_robot_panel_test robot_panel_test.cc)
target_link_libraries(heed_robot_panel_test PRIVATE heed_ui Qt5::Network Qt5::Test GTest::gtest)
gtest_discover_tests(heed_robot_panel_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 300)
