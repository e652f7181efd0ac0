# heed_scenario_bridge: what turns a scenario into what the recogniser
# takes, so that nothing below it sees engine/sim (architecture.md): the
# desk layout a scenario describes, the simulator as a frame source (the EGL
# renderer), recognising a scenario, and a scenario's desk as a task
# script's. It depends on the simulator and the recogniser, never the other
# way round; the link_closure test (tests/cmake) holds the recogniser to it.
add_library(heed_scenario_bridge
  desk_layout_from_scenario.cc
  simulator_source.cc
  recognize_scenario.cc
  task_desk_from_scenario.cc
)
heed_module_headers(heed_scenario_bridge engine/scenario_bridge)
target_link_libraries(heed_scenario_bridge
  PUBLIC heed_sim heed_io heed_perception heed_pipeline heed_task
  PRIVATE heed_render)
