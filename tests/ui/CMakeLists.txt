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
  trv_bars_test.cc
  confidence_plot_test.cc
)
target_link_libraries(heed_views_test PRIVATE heed_ui Qt5::Test GTest::gtest)
gtest_discover_tests(heed_views_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 300)

# The robot panel (issue 12): driven through its buttons against an
# in-process Simon on a free loopback port.
add_executable(heed_robot_panel_test robot_panel_test.cc)
target_link_libraries(heed_robot_panel_test PRIVATE heed_ui Qt5::Test GTest::gtest)
gtest_discover_tests(heed_robot_panel_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 300)
