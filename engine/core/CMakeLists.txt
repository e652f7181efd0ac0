add_library(heed_core
  atomic_file.cc
  block_face.cc
  camera_model.cc
  cpu_clock.cc
  worker_thread.cc
)
heed_module_headers(heed_core engine/core)
target_link_libraries(heed_core PUBLIC Eigen3::Eigen Threads::Threads)
