# The teaching station's widgets (issue 10). engine/ never sees Qt Widgets;
# everything with a window lives here and app/ only starts it.
set(CMAKE_AUTOMOC ON)

add_library(heed_ui STATIC
  main_window.cc
  pipeline_runner.cc
  transport.cc
  parameters_panel.cc
  qt_convert.cc
  label_layout.cc
  view_painter.cc
  camera_view.cc
  trv_bars.cc
  confidence_plot.cc
  review_panel.cc
  robot_panel.cc
)
heed_module_headers(heed_ui ui)
target_link_libraries(heed_ui
  PUBLIC Qt5::Widgets Qt5::Charts
         heed_core heed_io heed_perception heed_relevance heed_hammer heed_pipeline heed_task heed_robot
         ${OpenCV_LIBS} nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE heed_session heed_sim heed_scenario_bridge heed_consensus)
target_compile_definitions(heed_ui PRIVATE HEED_RESOURCE_DIR="${HEED_RESOURCE_DIR}")
# The confidence plot draws with QCustomPlot (docs/plotting.md: about 10x
# cheaper per redraw than QtCharts here); its CMake package needs PrintSupport.
find_package(Qt5 COMPONENTS PrintSupport REQUIRED)
find_package(QCustomPlot REQUIRED)
target_link_libraries(heed_ui PRIVATE QCustomPlot::QCustomPlot)
