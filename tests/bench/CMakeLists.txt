# Benchmarks (Google Benchmark); speed is measured here, never in tests.
if(NOT TARGET benchmark::benchmark)
  find_package(benchmark REQUIRED)
endif()
add_executable(saliency_bench saliency_bench.cc)
target_link_libraries(saliency_bench PRIVATE heed_saliency ${OpenCV_LIBS} benchmark::benchmark benchmark::benchmark_main)

add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE heed_render heed_sim benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(render_bench PRIVATE HEED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(track_bench track_bench.cc)
target_link_libraries(track_bench PRIVATE heed_perception heed_render heed_sim benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(track_bench PRIVATE HEED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(pipeline_bench pipeline_bench.cc)
target_link_libraries(pipeline_bench PRIVATE heed_pipeline heed_render heed_sim benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(pipeline_bench PRIVATE HEED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
