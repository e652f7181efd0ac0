# heed_io: frame sources (cameras, video files, image folders) and
# calibration files. The simulator's frame source is a scenario adapter
# (engine/scenario_bridge).
add_library(heed_io
  frame_source.cc
  image_folder_source.cc
  capture_source.cc
  camera_gap_monitor.cc
  calibration.cc
)
heed_module_headers(heed_io engine/io)
target_link_libraries(heed_io PUBLIC heed_core ${OpenCV_LIBS}
  PRIVATE nlohmann_json::nlohmann_json)
