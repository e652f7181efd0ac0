# heed_robot: Simon's desk model, the rosbridge v2 robot link (client) and
# Simon's stand-in server. Qt Core + Qt WebSockets only (no Widgets).
find_package(Qt5 5.15 REQUIRED COMPONENTS Core WebSockets)
add_library(heed_robot
  simon_world.cc
  robot_link.cc
  simon_server.cc
  rosbridge_json.cc
  bridge_reply.cc
)
heed_module_headers(heed_robot engine/robot)
target_link_libraries(heed_robot PUBLIC heed_core heed_sim heed_task
  PRIVATE heed_scenario_bridge Qt5::Core Qt5::WebSockets nlohmann_json::nlohmann_json)
