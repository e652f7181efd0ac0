add_library(heed_core
  camera_model.cc
)
target_link_libraries(heed_core PUBLIC Eigen3::Eigen)
