# Benchmarks (Google Benchmark); speed is measured here, never in tests.
if(NOT TARGET benchmark::benchmark)
  find_package(benchmark REQUIRED)
endif()
add_executable(saliency_bench saliency_bench.cc)
target_link_libraries(saliency_bench PRIVATE heed_saliency ${OpenCV_LIBS} benchmark::benchmark benchmark::benchmark_main)

add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE heed_render heed_sim apriltag::apriltag ${OpenCV_LIBS} benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(render_bench PRIVATE HEED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(track_bench track_bench.cc)
target_link_libraries(track_bench PRIVATE heed_perception heed_scenario_bridge heed_sim benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(track_bench PRIVATE HEED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(pipeline_bench pipeline_bench.cc)
target_link_libraries(pipeline_bench PRIVATE heed_pipeline heed_scenario_bridge heed_sim benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(pipeline_bench PRIVATE HEED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Not Google Benchmark: a table of the delay from each set-down to its
# action appearing live (provisional) and confirmed (docs/recognition.md).
add_executable(live_delay_bench live_delay_bench.cc)
target_link_libraries(live_delay_bench PRIVATE heed_pipeline heed_scenario_bridge heed_sim)
target_compile_definitions(live_delay_bench PRIVATE HEED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The confidence plot's candidates (docs/plotting.md): QtCharts, and Qwt and
# QCustomPlot when found; then the product's plot (heed_ui, QCustomPlot).
add_executable(plot_bench plot_bench.cc)
target_link_libraries(plot_bench PRIVATE Qt5::Widgets Qt5::Charts heed_ui)
target_compile_definitions(plot_bench PRIVATE HEED_BENCH_HAVE_UI)
find_package(Qt5 COMPONENTS PrintSupport QUIET)
if(Qt5PrintSupport_FOUND)
  find_package(QCustomPlot QUIET)
endif()
if(TARGET QCustomPlot::QCustomPlot)
  target_link_libraries(plot_bench PRIVATE QCustomPlot::QCustomPlot)
  target_compile_definitions(plot_bench PRIVATE HEED_BENCH_HAVE_QCUSTOMPLOT)
endif()
find_path(HEED_QWT_INCLUDE_DIR qwt_plot.h PATH_SUFFIXES qwt)
find_library(HEED_QWT_LIBRARY NAMES qwt-qt5)
if(HEED_QWT_INCLUDE_DIR AND HEED_QWT_LIBRARY)
  target_include_directories(plot_bench PRIVATE ${HEED_QWT_INCLUDE_DIR})
  target_link_libraries(plot_bench PRIVATE ${HEED_QWT_LIBRARY})
  target_compile_definitions(plot_bench PRIVATE HEED_BENCH_HAVE_QWT)
endif()

# Not Google Benchmark: the window's UI frame time (median, p95) while the
# default demonstration is processed live (docs/teaching-station.md).
add_executable(window_bench window_bench.cc)
target_link_libraries(window_bench PRIVATE heed_ui)
target_compile_definitions(window_bench PRIVATE HEED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
