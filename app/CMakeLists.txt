add_executable(heed
  main.cc
  commands.cc
  simulate_command.cc
  track_command.cc
  devset_command.cc
  run_command.cc
  eval_command.cc
  bench_command.cc
  scenario_args.cc
  recognize_command.cc
  source_spec.cc
)
target_compile_definitions(heed PRIVATE HEED_RESOURCE_DIR="${HEED_RESOURCE_DIR}")
target_link_libraries(heed PRIVATE heed_relevance heed_pipeline heed_task heed_io heed_perception heed_sim heed_render heed_eval ${OpenCV_LIBS})
