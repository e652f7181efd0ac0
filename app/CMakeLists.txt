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
  option_values.cc
  gui_command.cc
  render_command.cc
  export_command.cc
  consensus_command.cc
  simon_sim_command.cc
  send_command.cc
  record_command.cc
  replay_command.cc
  export_csv_command.cc
)
target_compile_definitions(heed PRIVATE HEED_RESOURCE_DIR="${HEED_RESOURCE_DIR}")
heed_module_headers(heed app)
target_link_libraries(heed PRIVATE heed_consensus heed_ui heed_robot heed_session heed_relevance heed_pipeline
  heed_task heed_io heed_perception heed_sim heed_render heed_scenario_bridge heed_eval ${OpenCV_LIBS})
