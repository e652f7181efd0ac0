# heed_io: frame sources (cameras, video files, image folders, the simulator)
# and calibration files.
add_library(heed_io
  frame_source.cc
  image_folder_source.cc
  capture_source.cc
  camera_gap_monitor.cc
  calibration.cc
  simulator_source.cc
)
target_link_libraries(heed_io PUBLIC heed_core heed_sim heed_render ${OpenCV_LIBS}
  PRIVATE nlohmann_json::nlohmann_json)
