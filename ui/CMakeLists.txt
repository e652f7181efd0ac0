# The teaching station's widgets (issue 10). engine/ never sees Qt Widgets;
# everything with a window lives here and app/ only starts it.
set(CMAKE_AUTOMOC ON)

add_library(heed_ui STATIC
  main_window.cc
  pipeline_runner.cc
  transport.cc
  parameters_panel.cc
  review_panel.cc
)
target_link_libraries(heed_ui PUBLIC
  Qt5::Widgets Qt5::Charts
  heed_pipeline heed_relevance heed_task heed_io heed_perception heed_sim heed_render
  ${OpenCV_LIBS})
target_compile_definitions(heed_ui PRIVATE HEED_RESOURCE_DIR="${HEED_RESOURCE_DIR}")
